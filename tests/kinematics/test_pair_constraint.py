"""closure/pair_constraint.py: J_c against finite differences of the closure error, across the
shipped robots; J_c qd = 0 along a motion that keeps the loop closed."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.closure.pair_constraint import constraint_jacobian, motion_basis, scaled

from .robots import SHIPPED, pair

ROBOTS = [name for name in SHIPPED if name != "nao_t14"]


def closure_error(p, model, data, q) -> np.ndarray:
    """The second tip seen from the grasp frame, as a twist in world axes at the tip."""
    pin.framesForwardKinematics(model, data, p.to_pinocchio(q))
    grasp = data.oMf[p.grasp_frame]
    local = pin.log6(grasp.actInv(data.oMf[p.tip_frames[1]])).vector
    rotation = grasp.rotation
    return np.concatenate([rotation @ local[:3], rotation @ local[3:]])


@settings(max_examples=30)
@given(st.sampled_from(ROBOTS), st.integers(0, 2**32 - 1))
def test_the_jacobian_matches_finite_differences(name, seed):
    p = pair(name)
    rng = np.random.default_rng(seed)
    q = rng.uniform(p.lower, p.upper)
    qd = rng.normal(size=p.n)
    model = p.with_grasp(q)  # closed at q: the error and its rate start from zero
    data = model.createData()
    h = 1e-6
    numeric = (closure_error(p, model, data, q + h * qd) - closure_error(p, model, data, q - h * qd)) / (2 * h)
    np.testing.assert_allclose(constraint_jacobian(p, data, q) @ qd, numeric, atol=1e-7 * (1 + np.abs(numeric).max()))


@settings(max_examples=20)
@given(st.sampled_from(ROBOTS), st.integers(0, 2**32 - 1))
def test_a_null_space_motion_keeps_the_loop_closed_to_second_order(name, seed):
    p = pair(name)
    rng = np.random.default_rng(seed)
    q = rng.uniform(p.lower, p.upper)
    model = p.with_grasp(q)
    data = model.createData()
    jacobian = constraint_jacobian(p, data, q)
    _, _, vt = np.linalg.svd(scaled(jacobian, p.length_scale))
    qd = vt[-1]  # in the null space
    for h in (1e-3, 5e-4):
        gap = np.linalg.norm(closure_error(p, model, data, q + h * qd))
        assert gap < 50 * h**2, (h, gap)


@settings(max_examples=20)
@given(st.sampled_from(ROBOTS), st.integers(0, 2**32 - 1))
def test_the_motion_basis_is_orthonormal_in_the_null_space(name, seed):
    p = pair(name)
    q = np.random.default_rng(seed).uniform(p.lower, p.upper)
    data = p.with_grasp(q).createData()
    m = p.n - 6 if p.n > 6 else 1
    basis = motion_basis(p, data, q, m)
    assert basis is not None  # a random configuration is generic: J_c has rank 6 for every shipped pair
    assert basis.shape == (p.n, m)
    np.testing.assert_allclose(basis.T @ basis, np.eye(m), atol=1e-12)
    np.testing.assert_allclose(constraint_jacobian(p, data, q) @ basis, 0.0, atol=1e-10)
    assert motion_basis(p, data, q, m + 1) is None  # the rank is not N - (m + 1)


@settings(max_examples=10)
@given(st.sampled_from(ROBOTS), st.integers(0, 2**32 - 1), st.integers(1, 6))
def test_the_batched_bases_span_what_each_basis_spans(name, seed, count):
    """motion_bases over a few configurations: each the same null space as motion_basis's (the
    same projector N N^T; a basis is one up to a rotation), None when one of them has another rank."""
    from nao_coop_kinematics.closure.pair_constraint import motion_bases

    p = pair(name)
    rng = np.random.default_rng(seed)
    qs = [rng.uniform(p.lower, p.upper) for _ in range(count)]
    data = p.with_grasp(qs[0]).createData()
    m = p.n - 6
    bases = motion_bases(p, data, qs, m)
    assert bases is not None and bases.shape == (count, p.n, m)
    for q, basis in zip(qs, bases):
        single = motion_basis(p, data, q, m)
        np.testing.assert_allclose(basis @ basis.T, single @ single.T, atol=1e-10)
    assert motion_bases(p, data, qs, m + 1) is None
