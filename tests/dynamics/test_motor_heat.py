"""model/motor_heat.py: each motor's Joule heat from Table 4 equals R I^2 of its motor constants."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.model.motor_heat import heat_coefficient, heat_coefficients, joule_heat

torques = st.floats(-3.0, 3.0, allow_nan=False)


@given(voltage=st.floats(1.0, 48.0), tau=torques, joint=st.integers(0, 9))
def test_the_heat_is_r_i_squared_of_the_motor_constants_at_any_voltage(config, voltage, tau, joint):
    motor = config.motors[joint]
    k_t = voltage / motor.no_load_speed  # omega_0 = U / k_t
    resistance = voltage / (motor.stall_torque / k_t)  # I_stall = tau_stall / k_t = U / R
    current = tau / motor.reduction / k_t
    taus = np.zeros(10)
    taus[joint] = tau
    heat = joule_heat(taus, heat_coefficients(config.motors))
    assert heat[joint] == pytest.approx(resistance * current**2, rel=1e-12, abs=1e-15)
    assert np.count_nonzero(np.delete(heat, joint)) == 0  # a passive joint heats nothing


@given(tau=st.lists(torques, min_size=10, max_size=10), scale=st.floats(-10.0, 10.0))
def test_the_heat_scales_with_the_square_of_the_torque(config, tau, scale):
    coefficients = heat_coefficients(config.motors)
    tau = np.array(tau)
    expected = scale**2 * joule_heat(tau, coefficients)
    np.testing.assert_allclose(joule_heat(scale * tau, coefficients), expected, rtol=1e-12, atol=1e-250)  # subnormals


def test_the_wrist_heats_about_11_7_times_more_than_joint_2_per_squared_torque(config):
    coefficients = heat_coefficients(config.motors)
    ratio = coefficients[4] / coefficients[1]
    assert ratio == pytest.approx((173.21 / 50.64) ** 2, rel=1e-12)
    assert ratio == pytest.approx(11.7, abs=0.05)
    # joint 2: 11900 rpm / 15.1 mNm / 173.21^2 = 2.75 W per N^2 m^2
    assert coefficients[1] == pytest.approx(11900 * 2 * np.pi / 60 / 15.1e-3 / 173.21**2, rel=1e-12)


def test_the_left_arm_heats_as_the_right_one(config):
    coefficients = heat_coefficients(config.motors)
    np.testing.assert_array_equal(coefficients[:5], coefficients[5:])
    assert [heat_coefficient(m) for m in config.motors] == list(coefficients)


def test_samples_by_joints_are_one_call():
    coefficients = np.arange(1.0, 11.0)
    tau = np.arange(30.0).reshape(3, 10)
    np.testing.assert_array_equal(joule_heat(tau, coefficients), coefficients * tau**2)
    with pytest.raises(ValueError, match="end with 10 joints"):
        joule_heat(np.zeros((3, 4)), coefficients)
