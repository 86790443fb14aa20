"""Computed torque for any described pair (control/control.computed_torque for NAO's).

The actuated joints' accelerations are the reference's plus the PD on their errors, and with
``ki`` an integral, qdd_A = qdd_ref,A + Kd (qd_ref,A - qd_A) + Kp (q_ref,A - q_A) + Ki z_A; the
dependent ones follow by
closure at the measured state (pair_closure.accelerations), and the torques are the pair's
CLIDM there (model/pair_dynamics.py), clamped at the peak torques. A redundant set of k > m
motors takes the least-power distribution (PairDynamics.inverse with m).

The joints' friction, as the URDF gives it (``<dynamics damping friction>``, which Pinocchio and
MuJoCo both read), is fed forward on every joint, and ``ki`` adds an integral of every joint's
error (control/tracking_terms.py: why each, the anti-windup, the reset).

With ``compiled`` a scheme's cycle (m motors) runs in one compiled call
(control/pair_control_kernel.py), the same numbers; a redundant set stays on this reference. One
difference: at a special configuration (J_c below rank N - m) with six dependent joints, the
compiled square route finds J_c,D singular and says ``singular`` where this says ``special``;
both command no torque.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from nao_coop_dynamics.control.pair_control_kernel import PairControlKernel
from nao_coop_dynamics.control.tracking_terms import JointIntegral, friction_feedforward
from nao_coop_dynamics.model.clidm import DynamicsStatus
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_kinematics.closure.pair_closure import PairClosure
from nao_coop_kinematics.model.arm_pair import ArmPair


def joint_friction(pair: ArmPair) -> tuple[np.ndarray, np.ndarray]:
    """Each joint's viscous [N m s/rad] and dry [N m] friction from the URDF (description order)."""
    return pair.model.damping[pair.v_index].copy(), pair.model.friction[pair.v_index].copy()


@dataclass(frozen=True)
class PairCommand:
    """tau: every joint's torque [N m] (zero off the actuated set), clamped; saturated: a clamp
    acted; status: the CLIDM's (``singular``: no finite torque; ``special``: J_c loses rank at the
    measured state; tau is zero for both)."""

    tau: np.ndarray
    saturated: bool
    status: str


class PairComputedTorque:
    """The law for ``actuated`` on ``dynamics`` (its model: the object held) with gains kp, kd."""

    def __init__(
        self,
        dynamics: PairDynamics,
        closure: PairClosure,
        kp: float,
        kd: float,
        peaks: np.ndarray,
        m: int,
        friction: tuple[np.ndarray, np.ndarray] | None = None,
        ki: float = 0.0,
        integral_limit: float = 0.01,
        compiled: bool = False,
    ):
        """friction: (viscous, dry) per joint to feed forward (:func:`joint_friction`); None: none.
        ki [1/s^3], integral_limit [rad s]: the integral (module docstring); ki 0: none.
        compiled: a scheme's cycle in the compiled kernel (the module docstring)."""
        self.dynamics, self.closure = dynamics, closure
        self.kp, self.kd, self.peaks, self.m = kp, kd, np.asarray(peaks, dtype=float), m
        self.friction = friction
        self.ki = ki
        self.integral = JointIntegral(dynamics.pair.n, integral_limit)
        self.saturated = False  # the last command's: the integral holds while a torque is clamped
        self.kernel = PairControlKernel(dynamics.pair, dynamics.model, self.peaks) if compiled else None

    def reset(self) -> None:
        """Empty the integral (a new reference after a recovery)."""
        self.integral.reset()

    def command(self, actuated: tuple[int, ...], q, qd, q_ref, qd_ref, qdd_ref, dt: float = 0.0) -> PairCommand:
        """The torques at the measured (q, qd) [rad, rad/s] for the reference (description order);
        ``dt`` [s]: the time since the last command, what the integral grows by (0: it holds)."""
        a = list(actuated)
        z = self.integral.grow(q_ref - q, dt, hold=self.saturated or not self.ki)
        extra = None if self.friction is None else friction_feedforward(*self.friction, qd, qd_ref)
        if self.kernel is not None and len(a) == self.m:
            integral = self.ki * z if self.ki else None
            tau, self.saturated, status = self.kernel.command(
                a, q, qd, q_ref, qd_ref, qdd_ref, self.kp, self.kd, integral, extra
            )
            return PairCommand(tau, self.saturated, status)
        qdd_a = qdd_ref[a] + self.kd * (qd_ref[a] - qd[a]) + self.kp * (q_ref[a] - q[a]) + self.ki * z[a]
        qdd = self.closure.accelerations(q, qd, qdd_a, actuated)
        try:
            result = self.dynamics.inverse(q, qd, qdd, actuated, self.m, extra)
        except ValueError:  # J_c's rank is not N - m here: a special configuration, no basis
            self.saturated = False  # no torque: nothing clamped (as the compiled cycle says)
            return PairCommand(np.zeros(len(q)), False, "special")
        if result.status == DynamicsStatus.SINGULAR:
            self.saturated = False
            return PairCommand(np.zeros(len(q)), False, str(result.status))
        tau = np.clip(result.tau, -self.peaks, self.peaks)
        self.saturated = bool(np.any(tau != result.tau))
        return PairCommand(tau, self.saturated, str(result.status))
