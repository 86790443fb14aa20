"""study/pair_trajectory.py: a case is closed at both ends and within the limits; a path under a
scheme keeps the loop closed, runs from q_start to q_end with the actuated joints on their
quintic, and its eta is the trapezoid of tau^T tau; the CLIDM's power balances along it."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kinematics.robots import pair

from nao_coop_dynamics.study.pair_trajectory import evaluate, pair_case
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.closure.pair_closure import PairClosure
from nao_coop_kinematics.planning.reference import quintic

ROBOTS = ["so101_pair", "ur5_pair", "baxter"]


def case_of(name: str, seed: int):
    p = pair(name)
    admissible = [v.actuated for v in pair_census(p).verdicts if v.admissible]
    rng = np.random.default_rng(seed)
    return p, admissible, pair_case(p, admissible, p.description.study, rng), rng


@settings(max_examples=6, deadline=None)
@given(st.sampled_from(ROBOTS), st.integers(0, 2**32 - 1))
def test_a_case_is_closed_at_both_ends_within_the_limits(name, seed):
    p, _, case, _ = case_of(name, seed)
    closure = PairClosure(p, case.model)
    for q in (case.q_start, case.q_end):
        assert np.linalg.norm(closure.error(q)) < 1e-11
        assert np.all(p.lower <= q) and np.all(q <= p.upper)
    low, high = p.description.study.object_mass
    assert low <= case.mass <= high


@pytest.mark.parametrize("name", ROBOTS)
def test_the_end_schemes_path_runs_closed_from_start_to_end(name):
    p, _, case, _ = case_of(name, 5)
    draws = p.description.study
    path = evaluate(p, case, case.end_scheme, draws.t_final, 60)
    assert path.status == "ok", path.status
    closure = PairClosure(p, case.model)
    rows = list(case.end_scheme)
    r, _, _ = quintic(path.t, draws.t_final)
    np.testing.assert_allclose(path.q[:, rows], case.q_start[rows] + np.outer(r, case.q_end[rows] - case.q_start[rows]))
    assert max(np.linalg.norm(closure.error(q)) for q in path.q) < 1e-11
    np.testing.assert_allclose(path.q[-1], case.q_end, atol=1e-6)
    squared = np.sum(path.tau**2, axis=1)
    assert path.eta == pytest.approx(float(np.sum((squared[1:] + squared[:-1]) / 2 * np.diff(path.t))), rel=1e-12)
    passive = [j for j in range(p.n) if j not in case.end_scheme]
    assert np.all(path.tau[:, passive] == 0.0)
    for k in range(0, 60, 15):  # the motors' power is the tree's: J_c qd = 0 at each sample
        np.testing.assert_allclose(closure.jacobian(path.q[k]) @ path.qd[k], 0.0, atol=1e-9)
