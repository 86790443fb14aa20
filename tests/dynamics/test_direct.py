"""Direct dynamics (KKT) and its integration: round trip of the CLIDM, power balance, closure drift."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.model.direct import ClosedChainDynamics
from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.schemes import parse_mask

from .strategies import ADMISSIBLE, grasped_model, random_regular_state, seeds


@settings(max_examples=30, deadline=None)
@given(seed=seeds, mask=st.sampled_from(ADMISSIBLE))
def test_direct_dynamics_of_clidm_torques_returns_the_accelerations(config, model, seed, mask):
    drawn = random_regular_state(config, model, seed, mask)
    if drawn is None:
        return
    grasped, _, _, q, qd, qdd, result = drawn
    solution = ClosedChainDynamics(grasped).accelerations(q, qd, result.tau)
    np.testing.assert_allclose(solution.qdd, qdd, rtol=1e-7, atol=1e-10 * max(1.0, np.abs(qdd).max()))


@pytest.mark.parametrize("seed", range(4))
def test_power_balance_along_an_integrated_motion(config, model, seed):
    """tau_act . qd_act = d/dt (kinetic + potential energy) along a simulated motion."""
    grasped, q, rng = grasped_model(config, model, 100 + seed)
    scheme = parse_mask("10100-10001")
    simulator = ClosedChainDynamics(grasped)
    data = grasped.createData()
    qd = ClosedChain(grasped).velocities(q, scheme, rng.normal(size=4) * 0.2)
    tau = np.zeros(10)
    # small torques: the arms weigh 1 kg, and a large torque spins them up within the run
    tau[scheme.actuated] = rng.normal(size=4) * 0.02
    dt = 1e-3

    def energy(q_k, qd_k):
        return pin.computeKineticEnergy(grasped, data, q_k, qd_k) + pin.computePotentialEnergy(grasped, data, q_k)

    energies, powers = [energy(q, qd)], [tau @ qd]
    for _ in range(100):
        q, qd, residual = simulator.step(q, qd, tau, dt)
        assert residual < 1e-9
        energies.append(energy(q, qd))
        powers.append(tau @ qd)
    # energy change over the run equals the work done; Simpson's rule, as the trapezoidal
    # rule's own O(dt^2) error (1e-5 here) would hide a real imbalance
    from scipy.integrate import simpson

    work = simpson(powers, dx=dt)
    assert abs((energies[-1] - energies[0]) - work) < 1e-5 * max(0.01, abs(work))


def test_closure_residual_stays_small_over_a_long_run(config, model):
    grasped, q, rng = grasped_model(config, model, 7)
    simulator = ClosedChainDynamics(grasped)
    qd = np.zeros(10)
    tau = np.zeros(10)  # free fall of the closed chain under gravity
    worst = 0.0
    for _ in range(500):
        q, qd, residual = simulator.step(q, qd, tau, 2e-3)
        worst = max(worst, residual)
    assert worst < 1e-9
    assert np.all(np.isfinite(q)) and np.abs(qd).max() < 50.0
