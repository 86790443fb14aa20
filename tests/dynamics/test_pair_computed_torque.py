"""control/pair_computed_torque.py: on the reference with no error the law's torques are the
CLIDM of the reference motion; a passive joint's friction reaches the motors through N
(N_A^T tau_A = N^T (Gamma + tau_f)); the peaks clamp and say so; a singular set gives zero."""

from __future__ import annotations

import numpy as np
import pytest
from kinematics.robots import pair

from nao_coop_dynamics.control.pair_computed_torque import PairComputedTorque, joint_friction
from nao_coop_dynamics.control.tracking_terms import FRICTION_SPEED
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.closure.pair_closure import PairClosure, closed_initial


def closed_state(name: str, seed: int = 2):
    p = closed_initial(pair(name))
    rng = np.random.default_rng(seed)
    m = p.n - 6
    dynamics, closure = PairDynamics(p), PairClosure(p)
    qd = dynamics.basis(p.q_initial, m) @ rng.normal(size=m)
    actuated = tuple(v.actuated for v in pair_census(p).admissible)[3]
    qdd = closure.accelerations(p.q_initial, qd, rng.normal(size=m), actuated)
    return p, dynamics, closure, p.q_initial, qd, qdd, actuated, m


@pytest.mark.parametrize("name", ["so101_pair", "baxter"])
def test_on_the_reference_the_law_is_the_clidm(name):
    p, dynamics, closure, q, qd, qdd, actuated, m = closed_state(name)
    law = PairComputedTorque(dynamics, closure, 400.0, 40.0, np.full(p.n, 1e6), m)
    command = law.command(actuated, q, qd, q, qd, qdd)
    np.testing.assert_allclose(command.tau, dynamics.inverse(q, qd, qdd, actuated).tau, atol=1e-9)
    assert not command.saturated


def test_the_friction_of_every_joint_reaches_the_motors_through_n():
    p, dynamics, closure, q, qd, qdd, actuated, m = closed_state("baxter")
    viscous, dry = np.full(p.n, 0.7), np.full(p.n, 0.3)
    law = PairComputedTorque(dynamics, closure, 0.0, 0.0, np.full(p.n, 1e6), m, (viscous, dry))
    tau = law.command(actuated, q, qd, q, qd, qdd).tau
    basis = dynamics.basis(q, m)
    friction = viscous * qd + dry * np.tanh(qd / FRICTION_SPEED)
    gamma = dynamics.tree_torques(q, qd, qdd) + friction
    np.testing.assert_allclose(basis[list(actuated)].T @ tau[list(actuated)], basis.T @ gamma, atol=1e-8)
    v, d = joint_friction(p)
    assert np.all(v == 0.7) and np.all(d == 0.0)  # Baxter's URDF: viscous only


def test_the_peaks_clamp_and_a_singular_set_gives_zero():
    p, dynamics, closure, q, qd, qdd, actuated, m = closed_state("so101_pair")
    law = PairComputedTorque(dynamics, closure, 400.0, 40.0, np.full(p.n, 1e-3), m)
    command = law.command(actuated, q, qd, q, qd, qdd)
    assert command.saturated and np.all(np.abs(command.tau) <= 1e-3)
    (bad,) = [v.actuated for v in pair_census(p).verdicts if not v.admissible]
    command = law.command(bad, q, qd, q, qd, qdd)
    assert command.status == "singular" and np.all(command.tau == 0.0)


def test_the_integral_grows_by_the_error_holds_when_clamped_and_resets():
    p, dynamics, closure, q, qd, qdd, actuated, m = closed_state("so101_pair")
    law = PairComputedTorque(dynamics, closure, 400.0, 40.0, np.full(p.n, 1e6), m, ki=100.0, integral_limit=0.01)
    q_ref = q + 0.001  # every joint 1 mrad behind
    law.command(actuated, q, qd, q_ref, qd, qdd, dt=0.0)
    assert np.all(law.integral.z == 0.0)  # no time passed
    law.command(actuated, q, qd, q_ref, qd, qdd, dt=0.5)
    np.testing.assert_allclose(law.integral.z, 0.0005)  # every joint's, not only the actuated ones'
    for _ in range(30):
        law.command(actuated, q, qd, q_ref, qd, qdd, dt=0.5)
    np.testing.assert_allclose(law.integral.z, 0.01)  # the anti-windup clamp
    plain = PairComputedTorque(dynamics, closure, 400.0, 40.0, np.full(p.n, 1e6), m)
    with_integral = law.command(actuated, q, qd, q_ref, qd, qdd, dt=0.0).tau
    assert not np.allclose(with_integral, plain.command(actuated, q, qd, q_ref, qd, qdd).tau)
    law.reset()
    assert np.all(law.integral.z == 0.0)
    clamped = PairComputedTorque(dynamics, closure, 400.0, 40.0, np.full(p.n, 1e-3), m, ki=100.0)
    clamped.command(actuated, q, qd, q_ref, qd, qdd, dt=0.5)  # saturates: the next step holds
    before = clamped.integral.z.copy()
    clamped.command(actuated, q, qd, q_ref, qd, qdd, dt=0.5)
    np.testing.assert_array_equal(clamped.integral.z, before)


def test_a_special_configuration_gives_zero_not_a_traceback(monkeypatch):
    p, dynamics, closure, q, qd, qdd, actuated, m = closed_state("so101_pair")
    law = PairComputedTorque(dynamics, closure, 400.0, 40.0, np.full(p.n, 1e6), m)

    def special(*args, **kwargs):
        raise ValueError("J_c's rank here is not 6: a special configuration")

    monkeypatch.setattr(dynamics, "inverse", special)
    command = law.command(actuated, q, qd, q, qd, qdd)
    assert command.status == "special" and np.all(command.tau == 0.0)
