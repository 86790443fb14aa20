"""study/pair_study.py: the two modes agree where they must (the end scheme's own path is the
shared motion), the shared mode's torques are the pair's CLIDM, rows are the same on any
number of workers, and the summary ranks by median eta."""

from __future__ import annotations

import math

import numpy as np
import pytest
from kinematics.robots import pair

from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_dynamics.study.pair_study import (
    PairStudySettings,
    choose_mode,
    per_scheme_trajectory,
    run_pair_study,
    scheme_summary,
)
from nao_coop_dynamics.study.pair_trajectory import evaluate, pair_case
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.schemes import joint_mask

SAMPLES = 30


def admissible_of(name):
    p = pair(name)
    return p, [v.actuated for v in pair_census(p).admissible]


@pytest.mark.parametrize("name", ["so101_pair", "ur5_pair"])
def test_the_end_scheme_has_the_same_eta_in_both_modes(name):
    p, admissible = admissible_of(name)
    settings = PairStudySettings(trajectories=1, seed=4, mode="shared", samples=SAMPLES)
    case = pair_case(p, admissible, p.description.study, np.random.default_rng([4, 0]))
    own = evaluate(p, case, case.end_scheme, p.description.study.t_final, SAMPLES)
    assert own.status == "ok"  # else the shared mode draws another case and this test says nothing
    shared = {r["scheme"]: r for r in run_pair_study(p, admissible, settings)}
    row = shared[joint_mask(case.end_scheme, p.n, p.n_first)]
    assert row["status"] == "ok" and row["eta"] == pytest.approx(own.eta, rel=1e-9)
    assert row["peak_ratio"] > 0


def test_the_shared_torques_are_the_clidm_on_the_shared_motion():
    p, admissible = admissible_of("so101_pair")
    case = pair_case(p, admissible, p.description.study, np.random.default_rng([2, 0]))
    motion = evaluate(p, case, case.end_scheme, p.description.study.t_final, SAMPLES)
    assert motion.status == "ok"
    rows = {r["scheme"]: r for r in run_pair_study(p, admissible, PairStudySettings(1, 2, "shared", SAMPLES))}
    dynamics = PairDynamics(p, case.model)
    for scheme in admissible[::40]:
        result = [dynamics.inverse(q, qd, qdd, scheme) for q, qd, qdd in zip(motion.q, motion.qd, motion.qdd)]
        tau = np.array([r.tau for r in result])
        row = rows[joint_mask(scheme, p.n, p.n_first)]
        if any(r.status == "singular" for r in result):
            assert row["status"] == "singular"
            continue
        squared = np.sum(tau**2, axis=1)
        eta = float(np.sum((squared[1:] + squared[:-1]) / 2 * np.diff(motion.t)))
        assert row["status"] == "ok" and row["eta"] == pytest.approx(eta, rel=1e-8)


def same(a: dict, b: dict) -> bool:
    return all(a[k] == b[k] or (isinstance(a[k], float) and math.isnan(a[k]) and math.isnan(b[k])) for k in a)


def test_rows_do_not_depend_on_the_workers():
    p, admissible = admissible_of("so101_pair")
    here = run_pair_study(p, admissible, PairStudySettings(3, 7, "shared", SAMPLES, workers=1))
    on_dask = run_pair_study(p, admissible, PairStudySettings(3, 7, "shared", SAMPLES, workers=2))
    assert [r["trajectory"] for r in here] == sorted(r["trajectory"] for r in here)
    assert len(here) == 3 * len(admissible) and all(same(a, b) for a, b in zip(here, on_dask, strict=True))


def test_the_per_scheme_rows_are_each_schemes_own_path():
    p, admissible = admissible_of("so101_pair")
    some = admissible[::50]
    settings = PairStudySettings(1, 3, "per-scheme", SAMPLES)
    rows = per_scheme_trajectory(p, some, 0, settings)
    case = pair_case(p, admissible[::50], p.description.study, np.random.default_rng([3, 0]))
    for scheme, row in zip(some, rows):
        path = evaluate(p, case, scheme, p.description.study.t_final, SAMPLES)
        assert row["status"] == path.status
        assert row["eta"] == pytest.approx(path.eta, rel=1e-10, nan_ok=True)  # the compiled kernel


def test_auto_chooses_by_the_number_of_paths():
    assert choose_mode("auto", 300, 209)[0] == "per-scheme"  # two SO-101s: the paper's study
    assert choose_mode("auto", 300, 3003)[0] == "shared"  # Baxter
    assert choose_mode("per-scheme", 300, 3003) == ("per-scheme", "requested")


def test_the_summary_ranks_by_median_eta_and_counts_bands():
    rows = [
        {"trajectory": t, "scheme": s, "status": status, "eta": eta, "peak_ratio": ratio}
        for t, s, status, eta, ratio in [
            (0, "a", "ok", 5.0, 0.5),
            (1, "a", "ok", 7.0, 1.5),
            (0, "b", "ok", 0.5, 0.1),
            (1, "b", "singular", math.nan, math.nan),
            (0, "c", "closure_failure", math.nan, math.nan),
        ]
    ]
    summary = scheme_summary(rows, (1.0, 6.0))
    assert [s["scheme"] for s in summary] == ["b", "a", "c"]
    assert summary[1] | {"median_eta": 6.0} == {
        "scheme": "a",
        "trajectories": 2,
        "ok": 2,
        "median_eta": 6.0,
        "above_peak_torque": 1,
        "bands": [0, 1, 1],
    }
    assert summary[0]["bands"] == [1, 0, 0] and summary[2]["ok"] == 0
