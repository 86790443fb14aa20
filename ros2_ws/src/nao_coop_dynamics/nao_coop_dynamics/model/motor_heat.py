"""The Joule heat of each motor from its joint torque and Table 4's motor data. Pure.

A DC motor of winding resistance R and torque constant k_t carries I = tau_m / k_t for a
motor torque tau_m = tau / n (joint torque tau, reduction n), and heats by R I^2. Table 4
gives no R nor k_t, but its stall torque and no-load speed fix their ratio: at stall
I_stall = U / R and tau_stall = k_t I_stall; unloaded, omega_0 = U / k_t. Hence
omega_0 / tau_stall = R / k_t^2 whatever the voltage U, and

    P = (omega_0 / tau_stall) (tau / n)^2.

Per N^2 m^2 of joint torque this is omega_0 / (tau_stall n^2): with one motor type at every
joint, the wrist (n = 50.64) heats (173.21 / 50.64)^2, about 11.7 times, more than joint 2.
The gear's own losses are left out (they heat the gearbox, not the winding). This is the
heat of eq. 48's eta resolved per motor: eta weighs every joint's tau^2 alike.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from nao_coop_kinematics.model.robot_config import Motor, fixed_array


def heat_coefficient(motor: Motor) -> float:
    """omega_0 / (tau_stall n^2): the motor's Joule heat per squared joint torque [W / (N m)^2]."""
    return motor.no_load_speed / (motor.stall_torque * motor.reduction**2)


def heat_coefficients(motors: Sequence[Motor]) -> np.ndarray:
    """:func:`heat_coefficient` of each joint's motor (``RobotConfig.motors``), read-only (joints,)."""
    return fixed_array([heat_coefficient(m) for m in motors])


def joule_heat(tau: np.ndarray, coefficients: np.ndarray) -> np.ndarray:
    """P_j = c_j tau_j^2: each motor's Joule heat [W].

    Args:
        tau: joint torques [N m], (..., joints): one sample, or samples by joints.
        coefficients: :func:`heat_coefficients`, (joints,).

    Returns:
        The heat per motor [W], the shape of ``tau``; a passive joint (tau 0) heats nothing.
    """
    tau = np.asarray(tau, dtype=float)
    if tau.ndim == 0 or tau.shape[-1] != len(coefficients):
        raise ValueError(f"tau must end with {len(coefficients)} joints, got shape {tau.shape}")
    return coefficients * tau**2
