"""CLIDM against the KKT solution, power balance, direct dynamics round trip, friction, singular status."""
from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.closure import ClosedChain
from nao_coop_kinematics.model import GraspedObject, with_grasp
from nao_coop_kinematics.sampling import random_grasp
from nao_coop_kinematics.schemes import parse_mask
from nao_coop_dynamics.clidm import ClosedLoopDynamics, PassiveFriction
from nao_coop_dynamics.direct import ClosedChainDynamics
from nao_coop_dynamics.objects import random_object

ADMISSIBLE = ["10100-10001", "11100-00100", "11000-10100", "10011-01000", "00001-11100", "10001-10001",
              "11110-00000", "01000-10011"]
seeds = st.integers(min_value=0, max_value=2**32 - 1)


def grasped_model(config, model, seed):
    rng = np.random.default_rng(seed)
    q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    grasped = random_object(model, q, (0.05, 0.5), (0.03, 0.15), rng)
    return with_grasp(model, q, grasped), q, rng


def regular_state(dynamics, q, scheme, rng, sigma=1e-2):
    from nao_coop_kinematics.closure import dependent_sigma

    if dependent_sigma(dynamics.chain.constraint_jacobian(q), scheme.dependent) < sigma:
        return None
    qd, qdd, result = dynamics.inverse_from_actuated(q, rng.normal(size=4), rng.normal(size=4), scheme)
    return qd, qdd, result


def random_regular_state(config, model, seed, mask):
    """A random object, scheme and closed state (q, qd, qdd) with its CLIDM; None near a singularity."""
    grasped, q, rng = grasped_model(config, model, seed)
    scheme = parse_mask(mask)
    dynamics = ClosedLoopDynamics(grasped)
    state = regular_state(dynamics, q, scheme, rng)
    return None if state is None else (grasped, dynamics, scheme, q, *state)


@settings(max_examples=40, deadline=None)
@given(seed=seeds, mask=st.sampled_from(ADMISSIBLE))
def test_clidm_equals_the_kkt_solution_with_the_same_actuated_joints(config, model, seed, mask):
    drawn = random_regular_state(config, model, seed, mask)
    if drawn is None:
        return
    grasped, dynamics, scheme, q, qd, qdd, result = drawn
    assert result.status == "ok"
    assert np.all(result.tau[scheme.dependent] == 0.0)
    # the same motion by Lagrange multipliers: M qdd + h = S^T tau + J_s^T lambda, solved
    # for the 4 actuator torques and the 6 multipliers together
    data = grasped.createData()
    mass = pin.crba(grasped, data, q)
    mass = np.triu(mass) + np.triu(mass, 1).T
    bias = pin.nonLinearEffects(grasped, data, q, qd)
    constraint = dynamics.chain.constraint_jacobian(q)
    selection = np.eye(10)[:, scheme.actuated]
    unknowns = np.linalg.solve(np.hstack([selection, constraint.T]), mass @ qdd + bias)
    np.testing.assert_allclose(result.tau[scheme.actuated], unknowns[:4], rtol=1e-8, atol=1e-9)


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


def test_friction_off_by_default_changes_nothing(config, model):
    grasped, q, rng = grasped_model(config, model, 3)
    scheme = parse_mask("11000-10100")
    qd, qdd, plain = ClosedLoopDynamics(grasped).inverse_from_actuated(q, np.ones(4), np.ones(4), scheme)
    explicit = ClosedLoopDynamics(grasped, PassiveFriction(0.0, 0.0)).inverse(q, qd, qdd, scheme)
    np.testing.assert_array_equal(plain.tau, explicit.tau)
    with_friction = ClosedLoopDynamics(grasped, PassiveFriction(viscous=0.01)).inverse(q, qd, qdd, scheme)
    assert not np.allclose(with_friction.tau, plain.tau)
    # friction on passive joints: its power is the dissipation, tau.qd grows by viscous |qd_dep|^2
    dep = scheme.dependent
    extra = (with_friction.tau - plain.tau) @ qd
    assert np.isclose(extra, 0.01 * qd[dep] @ qd[dep])


def test_singular_pose_gets_a_status_not_huge_numbers(config, model):
    q = random_grasp(config.lower_mdh, config.upper_mdh, np.random.default_rng(4))
    q[5] = q[0]  # theta1 = theta6: actuation singularity of scheme 5 (11100-01000)
    grasped = with_grasp(model, q, GraspedObject(0.2, np.zeros(3), np.eye(3) * 1e-4))
    result = ClosedLoopDynamics(grasped).inverse(q, np.zeros(10), np.zeros(10), parse_mask("11100-01000"))
    assert result.status == "singular" and np.all(np.isnan(result.tau))
    # an inadmissible scheme is singular everywhere
    result = ClosedLoopDynamics(grasped).inverse(q, np.zeros(10), np.zeros(10), parse_mask("01100-01100"))
    assert result.status == "singular"


def test_gravity_only_statics_hold_the_object(config, model):
    """At rest, CLIDM torques balance gravity: the KKT accelerations are zero."""
    grasped, q, _ = grasped_model(config, model, 9)
    scheme = parse_mask("10100-10001")
    result = ClosedLoopDynamics(grasped).inverse(q, np.zeros(10), np.zeros(10), scheme)
    solution = ClosedChainDynamics(grasped).accelerations(q, np.zeros(10), result.tau)
    np.testing.assert_allclose(solution.qdd, 0.0, atol=1e-8)


def test_reference_sample_exact_on_the_grid_interpolated_between():
    import numpy as np

    from nao_coop_dynamics.control import reference_sample

    times = [0.0, 0.01, 0.02]
    samples = [tuple(np.full(10, v) * s for s in (1.0, 2.0, 3.0)) for v in (0.0, 1.0, 2.0)]
    assert reference_sample(times, samples, 0.01, 0.006) is samples[1]  # lock-step: the sample itself
    between = reference_sample(times, samples, 0.0125, 0.006)
    assert np.allclose(between[0], 1.25) and np.allclose(between[2], 3.75)  # a real-time phase
    assert np.allclose(reference_sample(times, samples, 0.025, 0.006)[0], 2.0)  # past the last, within tolerance
    assert reference_sample(times, samples, 0.03, 0.006) is None  # the stream stopped
    assert reference_sample(times, samples, -0.001, 0.006) is None
