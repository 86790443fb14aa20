"""control/tracking_terms.py: the friction feed-forward's formula, and the integral's growth,
clamp, hold and reset, alone and over a controller's cycles."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.control.tracking_terms import FRICTION_SPEED, IntegralAction, JointIntegral, friction_feedforward

errors = st.lists(st.floats(-0.1, 0.1), min_size=3, max_size=3).map(np.array)


def test_the_feedforward_is_viscous_at_the_rate_and_dry_in_the_reference_s_direction():
    viscous, dry = np.array([0.01, 0.02, 0.0]), np.array([0.02, 0.0, 0.5])
    qd, qd_ref = np.array([0.3, -0.2, 0.05]), np.array([1.0, -1.0, 0.0])
    tau = friction_feedforward(viscous, dry, qd, qd_ref)
    np.testing.assert_allclose(tau, viscous * qd + dry * np.tanh(qd_ref / FRICTION_SPEED))
    assert tau[2] == 0.0  # at rest in the reference: no dry part, whatever the measured rate
    assert tau[0] == pytest.approx(0.01 * 0.3 + 0.02, rel=1e-6)  # moving: the whole dry friction


@given(st.lists(st.tuples(errors, st.floats(0.0, 0.5), st.booleans()), max_size=30), st.floats(1e-4, 0.1))
def test_the_integral_is_the_clamped_sum_of_the_errors_while_not_held(steps, limit):
    integral = JointIntegral(3, limit)
    expected = np.zeros(3)
    for error, dt, hold in steps:
        if not hold and dt > 0:
            expected = np.clip(expected + error * dt, -limit, limit)
        integral.grow(error, dt, hold)
        np.testing.assert_allclose(integral.z, expected, atol=1e-15)
    assert np.all(np.abs(integral.z) <= limit)
    integral.reset()
    assert np.all(integral.z == 0.0)


def test_the_action_adds_ki_z_to_the_accelerations_and_starts_again_after_a_gap():
    action = IntegralAction(3, limit=1.0, gap=0.03)
    q = np.zeros(3)
    reference = (np.full(3, 0.002), np.zeros(3), np.ones(3))
    assert action.reference(0.0, q, reference, 100.0)[2].tolist() == [1.0, 1.0, 1.0]  # the first cycle: no dt
    _, _, qdd = action.reference(0.01, q, reference, 100.0)
    np.testing.assert_allclose(qdd, 1.0 + 100.0 * 0.002 * 0.01)
    action.saturated = True  # a clamped torque: z holds
    np.testing.assert_allclose(action.reference(0.02, q, reference, 100.0)[2], qdd)
    action.saturated = False
    _, _, after_gap = action.reference(0.1, q, reference, 100.0)  # 80 ms without a cycle: stale input
    np.testing.assert_allclose(after_gap, 1.0)  # z emptied, then grown by nothing (the gap is not integrated)
    assert action.reference(0.11, q, reference, 0.0) is reference  # ki 0: the reference untouched
