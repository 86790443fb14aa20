"""The compiled torque distribution against the Python reference, on random problems."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.distribution import torque_distribution as reference
from nao_coop_dynamics.distribution import torque_distribution_kernel as compiled
from nao_coop_dynamics.distribution.torque_distribution import BOUNDED, FREE, INFEASIBLE, SKIPPED, InternalModel

from .strategies import distribution_problem as problem

FREE_TOL = 1e-10  # the closed form: rounding only
QP_TOL = 1e-6  # ProxQP to eps_abs 1e-10 in both, on differently compiled builds of it


def assert_same(mine, theirs, tol=FREE_TOL):
    np.testing.assert_array_equal(mine.status, theirs.status)
    scale = max(1.0, float(np.nanmax(np.abs(theirs.tau_free))))
    np.testing.assert_allclose(mine.tau_free, theirs.tau_free, rtol=0, atol=FREE_TOL * scale)
    np.testing.assert_allclose(mine.tau, theirs.tau, rtol=0, atol=tol * scale)
    np.testing.assert_allclose(mine.sigma, theirs.sigma, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(mine.internal, theirs.internal, rtol=0, atol=tol * 10 * scale)
    np.testing.assert_allclose(mine.missing, theirs.missing, rtol=0, atol=tol * 10 * scale)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), k=st.integers(4, 10), with_internal=st.booleans(), weighted=st.booleans())
def test_the_closed_form_equals_the_reference(seed, k, with_internal, weighted):
    rng, n_act, force, internal = problem(seed, k, batch=(7,))
    weights = rng.uniform(0.2, 5.0, size=k) if weighted else None
    internal = internal if with_internal else None
    target = rng.normal(size=6) if with_internal else None
    mine = compiled.distribute(n_act, force, weights=weights, internal=internal, target=target)
    theirs = reference.distribute(n_act, force, weights=weights, internal=internal, target=target)
    assert set(mine.status) == {FREE}
    assert_same(mine, theirs)
    np.testing.assert_allclose(np.einsum("nkj,nk->nj", n_act, mine.tau), force, rtol=1e-10, atol=1e-10)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), k=st.integers(4, 8), with_target=st.booleans(), stop=st.booleans())
def test_bounds_and_infeasibility_equal_the_reference(seed, k, with_target, stop):
    rng, n_act, force, internal = problem(seed, k, batch=(12,))
    target = rng.normal(size=6) if with_target else None
    # bounds that bind for some samples, that no torques can meet for others
    bound = rng.uniform(0.2, 1.5, size=k)
    args = dict(lower=-bound, upper=bound, internal=internal, target=target, stop_at_infeasible=stop)
    mine = compiled.distribute(n_act, force, **args)
    theirs = reference.distribute(n_act, force, **args)
    assert_same(mine, theirs, QP_TOL)
    served = np.isin(mine.status, [FREE, BOUNDED])
    assert np.all(np.abs(mine.tau[served]) <= bound * (1 + 1e-6))
    if stop and np.any(mine.status == INFEASIBLE):
        first = int(np.argmax(mine.status == INFEASIBLE))
        assert not np.any(mine.status[first + 1 :] == INFEASIBLE)
        assert np.all(np.isin(mine.status[first + 1 :], [FREE, SKIPPED]))


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), with_target=st.booleans())
def test_paths_with_their_own_bounds_stop_each_on_its_own(seed, with_target):
    """A (paths, samples) batch, bounds per path: each path stops at its own first infeasible
    sample, and every path equals its own call."""
    rng, n_act, force, internal = problem(seed, 5, batch=(4, 10))
    target = rng.normal(size=6) if with_target else None
    bound = rng.uniform(0.3, 1.5, size=(4, 1, 5))
    args = {"lower": -bound, "upper": bound, "internal": internal, "target": target, "stop_at_infeasible": True}
    mine = compiled.distribute(n_act, force, **args)
    assert_same(mine, reference.distribute(n_act, force, **args), QP_TOL)
    for p in range(4):
        one = {
            "lower": -bound[p, 0],
            "upper": bound[p, 0],
            "internal": InternalModel(internal.offset[p], internal.map[p]),
            "target": target,
            "stop_at_infeasible": True,
        }
        alone = compiled.distribute(n_act[p], force[p], **one)
        assert_same(alone, reference.distribute(n_act[p], force[p], **one), QP_TOL)
        np.testing.assert_array_equal(mine.status[p], alone.status)
        np.testing.assert_allclose(mine.tau[p], alone.tau, rtol=0, atol=QP_TOL * max(1.0, np.abs(alone.tau).max()))
        infeasible = np.flatnonzero(alone.status == INFEASIBLE)
        assert infeasible.size <= 1
        if infeasible.size:
            assert not np.any(alone.status[: infeasible[0]] == SKIPPED)


def test_a_feasible_binding_sample_is_solved_within_its_bounds():
    rng, n_act, force, _ = problem(3, 5)
    free = reference.distribute(n_act, force).tau
    other = free + np.linalg.svd(n_act.T)[2][4:].T @ np.array([2.0])
    bound = np.abs(other) * 1.01 + 0.01 * np.abs(other).max()
    mine = compiled.distribute(n_act, force, lower=-bound, upper=bound)
    assert mine.status[()] == BOUNDED
    assert np.all(np.abs(mine.tau) <= bound * (1 + 1e-9))
    np.testing.assert_allclose(n_act.T @ mine.tau, force, rtol=1e-9, atol=1e-10)
    assert_same(mine, reference.distribute(n_act, force, lower=-bound, upper=bound), QP_TOL)


def test_without_sigma_only_sigma_is_left_out():
    _, n_act, force, internal = problem(11, 7, batch=(9,))
    args = {"internal": internal, "target": np.ones(6), "lower": -np.ones(7), "upper": np.ones(7)}
    full = compiled.distribute(n_act, force, **args)
    lean = compiled.distribute(n_act, force, with_sigma=False, **args)
    assert np.all(np.isnan(lean.sigma)) and np.all(np.isfinite(full.sigma))
    # without sigma no QR is needed for the free samples (the semi-normal equations): the
    # same torques to rounding
    np.testing.assert_allclose(lean.tau, full.tau, rtol=0, atol=FREE_TOL * max(1.0, np.abs(full.tau).max()))
    np.testing.assert_array_equal(lean.status, full.status)


def test_batch_shapes_round_trip():
    _, n_act, force, internal = problem(5, 6, batch=(3, 4))
    mine = compiled.distribute(n_act, force, internal=internal, target=np.ones(6))
    assert mine.tau.shape == (3, 4, 6) and mine.status.shape == (3, 4) and mine.internal.shape == (3, 4, 6)
    single = compiled.distribute(
        n_act[1, 2], force[1, 2], internal=InternalModel(internal.offset[1, 2], internal.map[1, 2])
    )
    np.testing.assert_allclose(single.tau, compiled.distribute(n_act, force).tau[1, 2], atol=1e-12)
    assert single.status.shape == ()


@pytest.mark.parametrize(
    "change, message",
    [
        (dict(force=np.zeros(3)), "force"),
        (dict(weights=-np.ones(5)), "weights"),
        (dict(lower=np.ones(5)), "both torque bounds"),
        (dict(lower=np.ones(5), upper=np.zeros(5)), "exceeds"),
        (dict(target=np.zeros(6)), "internal wrench model"),
        (dict(lower=-np.ones(4), upper=np.ones(4)), "torque bounds"),
    ],
)
def test_bad_problems_raise_the_reference_s_error(change, message):
    _, n_act, force, _ = problem(1, 5)
    args = {"n_act": n_act, "force": force, **change}
    for module in (compiled, reference):
        with pytest.raises(ValueError, match=message):
            module.distribute(**args)


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), k=st.integers(4, 10), with_target=st.booleans(), stop=st.booleans())
def test_pairs_on_shared_paths_equal_the_gathered_call(seed, k, with_target, stop):
    """distribute_on_paths reads each pair's N_A and E from its path's 10-joint arrays: the same
    answer as distribute on the arrays gathered by numpy, to the bit."""
    rng = np.random.default_rng(seed)
    paths, n, pairs = 3, 6, 5
    basis = rng.normal(size=(paths, n, 10, 4))
    full_map = rng.normal(size=(paths, n, 6, 10))
    joints = np.array([np.sort(rng.choice(10, k, replace=False)) for _ in range(pairs)])
    path_of = rng.integers(0, paths, size=pairs)
    force = rng.normal(size=(pairs, n, 4))
    offset = rng.normal(size=(pairs, n, 6))
    bound = rng.uniform(0.3, 1.5, size=(pairs, 1, k))
    target = rng.normal(size=6) if with_target else None
    n_act = np.stack([basis[p][:, j, :] for p, j in zip(path_of, joints)])
    wrench_map = np.stack([full_map[p][:, :, j] for p, j in zip(path_of, joints)])
    args = {"lower": -bound, "upper": bound, "target": target, "stop_at_infeasible": stop}
    gathered = compiled.distribute(n_act, force, internal=InternalModel(offset, wrench_map), **args)
    mine = compiled.distribute_on_paths(basis, joints, path_of, force, offset=offset, paths_map=full_map, **args)
    for field in ("tau", "tau_free", "sigma", "internal", "missing"):
        np.testing.assert_array_equal(getattr(mine, field), getattr(gathered, field))
    np.testing.assert_array_equal(mine.status, gathered.status)


@pytest.mark.parametrize(
    "change, message",
    [
        (dict(joints=np.array([[0, 1, 2, 3, 10]])), "joint index"),
        (dict(path_of=np.array([2])), "path index"),
        (dict(paths_basis=np.zeros((2, 3, 10, 3))), "paths_basis"),
        (dict(offset=np.zeros((1, 3, 6))), "together"),
        (dict(force=np.zeros((1, 3, 3))), "force"),
    ],
)
def test_bad_gathered_problems_raise_one_clear_error(change, message):
    args = {
        "paths_basis": np.ones((2, 3, 10, 4)),
        "joints": np.array([[0, 1, 2, 3, 4]]),
        "path_of": np.array([1]),
        "force": np.zeros((1, 3, 4)),
        **change,
    }
    with pytest.raises(ValueError, match=message):
        compiled.distribute_on_paths(**args)
