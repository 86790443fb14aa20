"""control/pair_auto_choice.py: every scheme's predicted eta is the trapezoid of its CLIDM torques
(PairDynamics.inverse, scheme by scheme), and the choice is the brute-force one: the least eta
that keeps the margin and the peaks and saves more than the threshold, or none."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from kinematics.robots import pair

from nao_coop_dynamics.control.pair_auto_choice import PairAutoChoice
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_dynamics.study.pair_study import PairStudySettings, shared_motion
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.closure.pair_closure import closed_initial
from nao_coop_kinematics.model.arm_pair import peak_torques


@functools.cache
def setting(name: str, seed: int = 3):
    p = closed_initial(pair(name))
    admissible = [v.actuated for v in pair_census(p).admissible]
    motion = shared_motion(p, admissible, 0, PairStudySettings(trajectories=1, seed=seed, mode="shared", samples=41))
    path = motion.path
    reference = [(path.t[k], path.q[k], path.qd[k], path.qdd[k]) for k in range(0, 41, 8)]
    dynamics = PairDynamics(p, motion.case.model)
    return p, admissible, dynamics, reference, motion.case.end_scheme


def brute_force(p, admissible, dynamics, reference, current, margin, threshold, peaks):
    t = np.array([r[0] for r in reference])
    scored = []
    for scheme in admissible:
        results = [dynamics.inverse(q, qd, qdd, scheme) for _, q, qd, qdd in reference]
        tau = np.array([r.tau for r in results])
        eta = float(np.trapezoid(np.sum(tau**2, axis=1), t)) if np.isfinite(tau).all() else np.inf
        sigma = min(r.sigma for r in results)
        ratio = float(np.max(np.abs(tau[:, list(scheme)]) / peaks[list(scheme)])) if np.isfinite(eta) else np.inf
        scored.append((eta, scheme, sigma, ratio))
    current_eta = next(e for e, s, _, _ in scored if s == current)
    feasible = [(e, s) for e, s, sigma, ratio in scored if sigma >= margin and ratio <= 1.0 and e < current_eta]
    if not feasible:
        return None, current_eta, scored
    eta, scheme = min(feasible)
    return (scheme if 1.0 - eta / current_eta > threshold else None), current_eta, scored


@pytest.mark.parametrize("name", ["so101_pair", "ur5_pair"])
def test_the_predictions_are_each_schemes_clidm(name):
    p, admissible, dynamics, reference, current = setting(name)
    chooser = PairAutoChoice(dynamics, admissible, peak_torques(p))
    eta, ratio, _ = chooser.predictions(reference)
    _, _, scored = brute_force(p, admissible, dynamics, reference, current, 0.0, 0.0, peak_torques(p))
    for (expected, _, _, expected_ratio), got, got_ratio in list(zip(scored, eta, ratio))[::7]:
        if np.isfinite(expected):
            assert got == pytest.approx(expected, rel=1e-7)
            assert got_ratio == pytest.approx(expected_ratio, rel=1e-7)


# 0.3 and 0.4: the best ones fail the margin and the next are tried; 0.5: none keeps it; 0.995: none saves enough
@pytest.mark.parametrize(("margin", "threshold"), [(0.0, 0.0), (0.3, 0.0), (0.4, 0.1), (0.5, 0.0), (0.0, 0.995)])
def test_the_choice_is_the_brute_force_one(margin, threshold):
    p, admissible, dynamics, reference, current = setting("so101_pair")
    peaks = peak_torques(p)
    choice = PairAutoChoice(dynamics, admissible, peaks).choose(current, reference, margin, threshold)
    expected, current_eta, _ = brute_force(p, admissible, dynamics, reference, current, margin, threshold, peaks)
    assert choice.scheme == expected
    assert choice.current_eta == pytest.approx(current_eta, rel=1e-7)
    if expected is not None:
        assert choice.saving > threshold and choice.best_eta < choice.current_eta


def test_a_current_scheme_that_is_not_admissible_is_refused():
    p, admissible, dynamics, reference, _ = setting("so101_pair")
    chooser = PairAutoChoice(dynamics, admissible, peak_torques(p))
    (bad,) = [v.actuated for v in pair_census(p).verdicts if not v.admissible]
    with pytest.raises(ValueError, match="is not one of the admissible ones"):
        chooser.choose(bad, reference, 0.0, 0.0)


def test_a_long_reference_is_ranked_on_a_few_samples_and_judged_on_all():
    """200 samples ahead (what the manager buffers): the ranking runs on RANKING_SAMPLES of them,
    the choice keeps its margin and its peaks, saves, and states its eta and the current one's
    on the whole reference (each scheme's CLIDM, sample by sample)."""
    from nao_coop_dynamics.control.pair_auto_choice import RANKING_SAMPLES, thinned

    p = closed_initial(pair("so101_pair"))
    admissible = [v.actuated for v in pair_census(p).admissible]
    motion = shared_motion(p, admissible, 0, PairStudySettings(trajectories=1, seed=3, mode="shared", samples=200))
    path = motion.path
    reference = [(path.t[k], path.q[k], path.qd[k], path.qdd[k]) for k in range(len(path.t))]
    dynamics, peaks = PairDynamics(p, motion.case.model), peak_torques(p)
    current = motion.case.end_scheme
    choice = PairAutoChoice(dynamics, admissible, peaks).choose(current, reference, 0.05, 0.1)
    t = np.array([r[0] for r in reference])

    def whole(scheme):
        results = [dynamics.inverse(q, qd, qdd, scheme) for _, q, qd, qdd in reference]
        tau = np.array([r.tau for r in results])
        ratio = float(np.max(np.abs(tau[:, list(scheme)]) / peaks[list(scheme)]))
        return float(np.trapezoid(np.sum(tau**2, axis=1), t)), ratio, min(r.sigma for r in results)

    current_eta, _, _ = whole(current)
    assert choice.current_eta == pytest.approx(current_eta, rel=1e-7)
    assert choice.scheme is not None  # this motion has a better scheme
    eta, ratio, sigma = whole(choice.scheme)
    assert choice.best_eta == pytest.approx(eta, rel=1e-7) and ratio <= 1.0 and sigma >= 0.05
    assert choice.saving > 0.1 and choice.saving == pytest.approx(1.0 - eta / current_eta, rel=1e-9)
    few = thinned(reference, RANKING_SAMPLES)
    assert len(few) == RANKING_SAMPLES and few[0] is reference[0] and few[-1] is reference[-1]
    assert thinned(reference[:3], RANKING_SAMPLES) == reference[:3]
