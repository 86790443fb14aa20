"""The compiled closure (closure_kernel.ClosureKernel) against the Python reference
(closure.ClosedChain, reference.plan_path's loop): positions, rates, the kinematics node's
cycle and whole paths, on random grasps and all 210 schemes (joint 10 actuated or not), to
1e-10 relative; and nao_coop_dynamics' kernel, which compiles the same C++, agrees."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.closure.closure import ClosedChain, ClosureError, dependent_sigma
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.closure.sampling import random_grasp
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.planning.reference import quintic
from nao_coop_kinematics.schemes import all_schemes

from .tolerances import close, close_sigma

seeds = st.integers(min_value=0, max_value=2**32 - 1)
schemes = st.sampled_from(all_schemes())


def grasped(config, model, seed):
    rng = np.random.default_rng(seed)
    q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    return with_grasp(model, q, None), q, rng


@settings(max_examples=60, deadline=None)
@given(seed=seeds, scheme=schemes, spread=st.floats(0.0, 0.3))
def test_positions(config, model, seed, scheme, spread):
    g, q, rng = grasped(config, model, seed)
    chain, kernel = ClosedChain(g), ClosureKernel(g)
    q_act = q[scheme.actuated] + rng.uniform(-spread, spread, 4)
    reference = chain.solve_positions(scheme, q_act, q)
    compiled = kernel.solve_positions(scheme, q_act, q)
    assert compiled.status == reference.status
    if reference.status != "unreachable":
        close(compiled.q, reference.q, scale=1.0)
        close_sigma(compiled.min_sigma, reference.min_sigma)
        assert abs(compiled.iterations - reference.iterations) <= 1
        close(kernel.residual(compiled.q), chain.residual(compiled.q), scale=1e-12)


@settings(max_examples=60, deadline=None)
@given(seed=seeds, scheme=schemes)
def test_rates(config, model, seed, scheme):
    g, q, rng = grasped(config, model, seed)
    chain, kernel = ClosedChain(g), ClosureKernel(g)
    qd_act, qdd_act = rng.normal(size=4), rng.normal(size=4)
    close_sigma(kernel.sigma(q, scheme), dependent_sigma(chain.constraint_jacobian(q), scheme.dependent))
    try:
        qd = chain.velocities(q, scheme, qd_act)
        qdd = chain.accelerations(q, qd, scheme, qdd_act)
    except ClosureError:
        with pytest.raises(ClosureError):
            kernel.rates(q, scheme, qd_act, qdd_act)
        return
    k_qd, k_qdd, _ = kernel.rates(q, scheme, qd_act, qdd_act)
    close(k_qd, qd)
    close(k_qdd, qdd)
    # the constraint holds at the rates: J_s qd = 0
    assert np.abs(chain.constraint_jacobian(q) @ k_qd).max() <= 1e-10 * max(1.0, np.abs(k_qd).max())


@settings(max_examples=30, deadline=None)
@given(seed=seeds, scheme=schemes)
def test_closure_state_of_the_kinematics_node(config, model, seed, scheme):
    g, q, rng = grasped(config, model, seed)
    chain, kernel = ClosedChain(g), ClosureKernel(g)
    q_act, qd_act = q[scheme.actuated] + rng.uniform(-0.05, 0.05, 4), rng.normal(size=4)
    warm = q + rng.normal(scale=1e-3, size=10)
    reference = chain.solve_positions(scheme, q_act, warm)
    compiled = kernel.closure_state(scheme, q_act, qd_act, warm)
    assert compiled.status == reference.status
    if reference.status == "ok":
        close(compiled.q, reference.q, scale=1.0)
        close(compiled.qd, chain.velocities(reference.q, scheme, qd_act))
    else:
        assert np.isnan(compiled.qd).all()


def quintic_path(q, scheme, rng, samples=60, duration=1.0, spread=0.3):
    t = np.linspace(0.0, duration, samples)
    r, rd, rdd = quintic(t, duration)
    delta = rng.uniform(-spread, spread, 4)
    start = q[scheme.actuated]
    return t[1] - t[0], start + np.outer(r, delta), np.outer(rd, delta), np.outer(rdd, delta)


@settings(max_examples=25, deadline=None)
@given(seed=seeds, scheme=schemes, with_rates=st.booleans())
def test_a_whole_path_in_one_call(config, model, seed, scheme, with_rates):
    """Each sample equals the Python solve from the same warm start (the kernel's predictor)."""
    g, q, rng = grasped(config, model, seed)
    chain, kernel = ClosedChain(g), ClosureKernel(g)
    dt, q_act, qd_act, qdd_act = quintic_path(q, scheme, rng)
    path = kernel.solve_path(scheme, q_act, q, dt, *((qd_act, qdd_act) if with_rates else ()))
    assert (path.qd is None) == (not with_rates)
    previous, current = q, q
    qd, qdd = np.zeros(10), np.zeros(10)
    for k in range(len(q_act)):
        if k == 0:
            warm = q
        elif with_rates:
            warm = current + qd * dt + 0.5 * qdd * dt * dt
        else:
            warm = 2 * current - previous
        reference = chain.solve_positions(scheme, q_act[k], warm)
        assert path.status[k] == reference.status, k
        if reference.status == "unreachable":
            assert path.solved == k and np.isnan(path.q[k + 1 :]).all()
            return
        close(path.q[k], reference.q, scale=1.0)
        close_sigma(path.sigma[k], reference.min_sigma)
        if with_rates:
            if reference.status != "ok":
                assert path.solved == k
                return
            qd = chain.velocities(reference.q, scheme, qd_act[k])
            qdd = chain.accelerations(reference.q, qd, scheme, qdd_act[k])
            # the reference's rates at the kernel's q; q agrees to 1e-10, the rates as far as that carries
            close(path.qd[k], qd, rtol=1e-8)
            close(path.qdd[k], qdd, rtol=1e-8)
            qd, qdd = path.qd[k], path.qdd[k]
        previous, current = current, path.q[k]
    assert path.ok and path.solved == len(q_act)


def test_a_path_stops_at_its_first_unreachable_sample(config, model):
    g, q, _ = grasped(config, model, 7)
    scheme = all_schemes()[0]
    kernel = ClosureKernel(g)
    q_act = np.repeat(q[scheme.actuated][None, :], 5, axis=0)
    q_act[2] += 3.0  # far outside the arms' reach
    path = kernel.solve_path(scheme, q_act, q, 0.01)
    assert path.solved == 2 and not path.ok
    assert path.status[2] == "unreachable" and np.isnan(path.q[3:]).all()
    with pytest.raises(ValueError, match="both or neither"):
        kernel.solve_path(scheme, q_act, q, 0.01, qd_act=np.zeros((5, 4)))
    with pytest.raises(ValueError, match="q_act"):
        kernel.solve_path(scheme, q_act[:, :3], q, 0.01)


@settings(max_examples=10, deadline=None)
@given(seed=seeds, scheme=schemes)
def test_the_dynamics_kernel_compiles_the_same_closure(config, model, seed, scheme):
    from nao_coop_dynamics.kernel import Kernel  # the dynamics package may import this one, not the reverse

    g, q, rng = grasped(config, model, seed)
    q_act = q[scheme.actuated] + rng.uniform(-0.1, 0.1, 4)
    a, b = ClosureKernel(g).solve_positions(scheme, q_act, q), Kernel(g).solve_positions(scheme, q_act, q)
    assert a.status == b.status and a.iterations == b.iterations
    close(a.q, b.q, rtol=1e-14, scale=1.0)
