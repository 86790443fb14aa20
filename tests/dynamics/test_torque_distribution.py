"""Torque distribution on random problems: exact delivery, least norm, targets, bounds, batching."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.distribution.torque_distribution import (
    BOUNDED,
    FREE,
    INFEASIBLE,
    WRENCH_SCALE,
    InternalModel,
    distribute,
)

from .strategies import distribution_problem as problem


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), k=st.integers(4, 10))
def test_delivers_the_force_with_least_norm(seed, k):
    _, n_act, force, _ = problem(seed, k)
    result = distribute(n_act, force)
    np.testing.assert_allclose(n_act.T @ result.tau, force, rtol=1e-10, atol=1e-11)
    np.testing.assert_allclose(result.tau, np.linalg.lstsq(n_act.T, force, rcond=None)[0], rtol=1e-9, atol=1e-11)
    assert result.status[()] == FREE


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), k=st.integers(5, 10))
def test_a_target_in_the_internal_space_is_reached_else_the_closest_point(seed, k):
    rng, n_act, force, internal = problem(seed, k)
    other = distribute(n_act, force).tau + np.linalg.svd(n_act.T)[2][4:].T @ rng.normal(size=k - 4)
    target = internal.offset - internal.map @ other
    result = distribute(n_act, force, internal=internal, target=target)
    np.testing.assert_allclose(n_act.T @ result.tau, force, rtol=1e-10, atol=1e-10)
    if k - 4 <= 6:  # the internal space maps injectively: exactly reached
        np.testing.assert_allclose(result.internal, target, atol=1e-8)
        np.testing.assert_allclose(result.missing, 0.0, atol=1e-8)
    # any target: no solution comes closer (scaled norm), and reached + missing = target
    wild = rng.normal(size=6) * 5
    closest = distribute(n_act, force, internal=internal, target=wild)
    np.testing.assert_allclose(closest.internal + closest.missing, wild, atol=1e-12)
    for _ in range(20):
        trial = closest.tau + np.linalg.svd(n_act.T)[2][4:].T @ rng.normal(scale=0.1, size=k - 4)
        miss = wild - (internal.offset - internal.map @ trial)
        assert np.linalg.norm(WRENCH_SCALE * miss) >= np.linalg.norm(WRENCH_SCALE * closest.missing) - 1e-9


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), k=st.integers(5, 8), with_target=st.booleans())
def test_bounds(seed, k, with_target):
    rng, n_act, force, internal = problem(seed, k)
    target = rng.normal(size=6) if with_target else None
    free = distribute(n_act, force, internal=internal, target=target)
    # bounds met by another solution: the QP finds one, still delivering the force
    other = free.tau + np.linalg.svd(n_act.T)[2][4:].T @ rng.normal(size=k - 4)
    bound = np.abs(other) * 1.01 + 0.01 * np.abs(other).max()
    result = distribute(n_act, force, lower=-bound, upper=bound, internal=internal, target=target)
    assert result.status[()] in (FREE, BOUNDED)
    assert np.all(np.abs(result.tau) <= bound * (1 + 1e-6))
    np.testing.assert_allclose(n_act.T @ result.tau, force, rtol=1e-9, atol=1e-10)
    if not with_target:
        assert result.tau @ result.tau <= other @ other * (1 + 1e-6)
    hopeless = distribute(n_act, force, lower=-1e-9 * np.ones(k), upper=1e-9 * np.ones(k))
    assert hopeless.status[()] == INFEASIBLE


def test_batched_equals_one_by_one():
    _, n_act, force, internal = problem(7, 6, batch=(5, 3))
    target = np.ones(6)
    bound = 0.8 * np.ones(6)
    batched = distribute(n_act, force, lower=-bound, upper=bound, internal=internal, target=target)
    assert {FREE, BOUNDED, INFEASIBLE} >= set(batched.status.ravel())
    for i in range(5):
        for j in range(3):
            one = distribute(
                n_act[i, j],
                force[i, j],
                lower=-bound,
                upper=bound,
                internal=InternalModel(internal.offset[i, j], internal.map[i, j]),
                target=target,
            )
            np.testing.assert_allclose(batched.tau[i, j], one.tau, atol=1e-9)
            assert batched.status[i, j] == one.status[()]


@pytest.mark.parametrize(
    "kwargs, fragment",
    [
        ({"weights": -np.ones(5)}, "weights"),
        ({"lower": -np.ones(5)}, "both torque bounds"),
        ({"target": np.zeros(6)}, "needs the internal"),
        ({"lower": np.ones(5), "upper": -np.ones(5)}, "exceeds"),
    ],
)
def test_bad_input(kwargs, fragment):
    _, n_act, force, _ = problem(0, 5)
    with pytest.raises(ValueError, match=fragment):
        distribute(n_act, force, **kwargs)
    with pytest.raises(ValueError, match="N_A must be"):
        distribute(n_act[:3], force)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), k=st.integers(5, 8), width=st.floats(0.05, 1.5))
def test_infeasible_exactly_when_no_torques_within_the_bounds_exist(seed, k, width):
    """The verdict against an independent oracle: a linear program (HiGHS, scipy) that looks for
    torques with N_A^T tau = b inside the box, and its margin (the largest box shrink it survives),
    so that problems on the edge (margin ~ 0) are left out."""
    from scipy.optimize import linprog

    rng, n_act, force, _ = problem(seed, k)
    bound = width * rng.uniform(0.5, 1.5, size=k)
    # max s with N_A^T tau = b and |tau_j| <= bound_j - s: s > 0 feasible with room, s < 0 not
    c = np.zeros(k + 1)
    c[-1] = -1.0
    a_ub = np.block([[np.eye(k), np.ones((k, 1))], [-np.eye(k), np.ones((k, 1))]])
    b_ub = np.concatenate([bound, bound])
    a_eq = np.hstack([n_act.T, np.zeros((4, 1))])
    lp = linprog(c, A_ub=a_ub, b_ub=b_ub, A_eq=a_eq, b_eq=force, bounds=[(None, None)] * k + [(None, 10.0)])
    assert lp.status == 0
    margin = lp.x[-1]
    if abs(margin) < 1e-6 * max(1.0, bound.max()):
        return  # on the edge: either verdict is right to rounding
    result = distribute(n_act, force, lower=-bound, upper=bound)
    assert (result.status[()] == INFEASIBLE) == (margin < 0), (margin, result.status[()])
