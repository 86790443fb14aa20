"""study/pair_redundant_study.py: on the shared motion a set's least power never exceeds its best
contained scheme's (that scheme's torques are one of the set's solutions), the peaks only raise
it, every set contains an admissible scheme and none is left out, a squeeze moves the internal
force towards the target and leaves the motion's force as it is, and the summary ranks."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from kinematics.robots import pair

from nao_coop_dynamics.distribution.torque_distribution import InternalModel, distribute, wrench_scale
from nao_coop_dynamics.model.every_scheme_torques import EverySchemeTorques
from nao_coop_dynamics.model.pair_internal_wrench import PairInternalWrench
from nao_coop_dynamics.study.pair_redundant_study import (
    PairRedundantSettings,
    redundant_sets,
    redundant_trajectory,
    run_pair_redundant_study,
    set_summary,
)
from nao_coop_dynamics.study.pair_study import shared_motion
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.closure.pair_closure import closed_initial
from nao_coop_kinematics.schemes import joint_mask

SAMPLES = 40


def study_pair(name):
    p = closed_initial(pair(name))
    return p, [v.actuated for v in pair_census(p).admissible]


@pytest.mark.parametrize(("name", "k"), [("so101_pair", 5), ("so101_pair", 6), ("ur5_pair", 7)])
def test_a_sets_least_power_is_at_most_its_best_schemes(name, k):
    p, admissible = study_pair(name)
    settings = PairRedundantSettings(trajectories=1, seed=2, actuated=k, samples=SAMPLES, squeeze=0.0)
    sets = redundant_sets(p.n, admissible, k)
    torques = EverySchemeTorques(p.n, len(admissible[0]), np.array(admissible))
    rows = redundant_trajectory(p, admissible, sets, torques, 0, settings)
    assert [r["set"] for r in rows] == [joint_mask(s, p.n, p.n_first) for s in sets]
    compared = 0
    for r in rows:
        if r["status"] == "singular" or math.isnan(r["eta_best_scheme"]):
            continue
        compared += 1
        assert r["eta_free"] <= r["eta_best_scheme"] * (1 + 1e-9) + 1e-12
        if r["status"] == "ok":
            assert r["eta"] >= r["eta_free"] * (1 - 1e-9) - 1e-12
        assert set(np.flatnonzero([c == "1" for c in r["best_scheme"].replace("-", "")])) <= set(
            np.flatnonzero([c == "1" for c in r["set"].replace("-", "")])
        )
    assert compared > len(rows) // 2


def test_the_sets_are_every_superset_of_an_admissible_scheme():
    p, admissible = study_pair("so101_pair")
    for k in (5, 7):
        sets = redundant_sets(p.n, admissible, k)
        brute = [s for s in itertools.combinations(range(p.n), k) if any(set(a) <= set(s) for a in admissible)]
        assert sets == brute


def test_a_squeeze_moves_the_internal_force_towards_its_target_and_keeps_the_motion():
    p, admissible = study_pair("so101_pair")
    settings = PairRedundantSettings(trajectories=1, seed=2, actuated=6, samples=SAMPLES, squeeze=2.0)
    motion = shared_motion(p, admissible, 0, settings)
    wrench = PairInternalWrench(p, motion.case.model)
    actuated = list(redundant_sets(p.n, admissible, 6)[0])
    path = motion.path
    affine = [wrench.affine(*s, actuated) for s in zip(path.q, path.qd, path.qdd, motion.gamma)]
    model = InternalModel(np.stack([a[0] for a in affine]), np.stack([a[1] for a in affine]))
    target = np.stack([wrench.squeeze(q, 2.0) for q in path.q])
    n_act = motion.basis[:, actuated, :]
    plain = distribute(n_act, motion.force, internal=model, length_scale=p.length_scale)
    squeezed = distribute(n_act, motion.force, internal=model, target=target, length_scale=p.length_scale)
    for result in (plain, squeezed):  # the motion's generalized force, both ways
        np.testing.assert_allclose(np.einsum("tkm,tk->tm", n_act, result.tau), motion.force, atol=1e-8)
    reached = model.offset - np.einsum("tik,tk->ti", model.map, squeezed.tau)
    np.testing.assert_allclose(reached, squeezed.internal, atol=1e-8)
    scale = wrench_scale(p.length_scale)  # the least squares' weights
    closer = np.linalg.norm(scale * (target - squeezed.internal), axis=1)
    assert np.all(closer <= np.linalg.norm(scale * (target - plain.internal), axis=1) + 1e-9)


def test_the_study_runs_and_the_summary_ranks(tmp_path):
    p, admissible = study_pair("so101_pair")
    settings = PairRedundantSettings(trajectories=2, seed=1, actuated=5, samples=SAMPLES, workers=1, squeeze=2.0)
    sets, rows = run_pair_redundant_study(p, admissible, settings)
    assert len(rows) == 2 * len(sets)
    squeezed = [r for r in rows if not math.isnan(r["eta_squeeze"])]  # within the peaks with the squeeze too
    assert squeezed and all(r["status"] == "ok" for r in squeezed)
    summary = set_summary(rows)
    medians = [s["median_eta"] for s in summary if not math.isnan(s["median_eta"])]
    assert medians == sorted(medians) and len(summary) == len(sets)
    with pytest.raises(ValueError, match="sets of more motors are 5 to 10"):
        run_pair_redundant_study(p, admissible, PairRedundantSettings(trajectories=1, seed=0, actuated=4, samples=10))
