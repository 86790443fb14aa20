"""The compiled control cycle of a described pair (``nao_coop_native.PairControlCycle``, C++ at
run-time sizes: ``src/core/pair_control.hpp``): the numbers of the readable law
(control/pair_computed_torque.py, ``compiled=False``), which it is tested against
(tests/dynamics/test_pair_control_kernel.py), in one call per cycle; at a special configuration
the square route says ``singular`` for the law's ``special`` (pair_computed_torque's docstring). Its model is the law's
``pin.Model`` itself, carried across by ``saveToString``.
"""

from __future__ import annotations

import nao_coop_native
import numpy as np
import pinocchio as pin

from nao_coop_dynamics.model.clidm import NEAR_SINGULAR_SIGMA, DynamicsStatus
from nao_coop_kinematics.analysis.pair_census import ADMISSIBLE_SIGMA
from nao_coop_kinematics.closure.closure_kernel import status_table
from nao_coop_kinematics.model.arm_pair import ArmPair

STATUS = status_table(nao_coop_native.DynamicsStatus, DynamicsStatus)
STATUS_NAMES = tuple(str(status) for status in STATUS)  # by code: no enum conversion per cycle


class PairControlKernel:
    """The cycle of ``pair`` on ``model`` (its model with the object held) clamped at ``peaks``."""

    def __init__(self, pair: ArmPair, model: pin.Model, peaks: np.ndarray):
        self.native = nao_coop_native.PairControlCycle(
            model.saveToString(),
            [int(i) for i in pair.q_index],
            [int(i) for i in pair.v_index],
            int(pair.tip_frames[1]),
            int(pair.grasp_frame),
            pin.neutral(model),
            pair.length_scale,
            np.asarray(peaks, dtype=float),
            ADMISSIBLE_SIGMA,
            NEAR_SINGULAR_SIGMA,
        )
        self.zeros = np.zeros(pair.n)

    def outcome(self, actuated, q, qd, q_ref, qd_ref, qdd_ref, kp, kd, accel_extra=None, gamma_extra=None):
        """One cycle (pair_control.hpp's ``command``) as the compiled code gives it.

        Returns:
            The ``PairCommandOutcome``: tau, saturated, clamped, tracking_error, status, special, sigma.
        """
        z = self.zeros
        return self.native.command(
            q, qd, q_ref, qd_ref, qdd_ref, actuated, kp, kd,
            z if accel_extra is None else accel_extra, z if gamma_extra is None else gamma_extra,
        )  # fmt: skip

    def command(self, actuated, q, qd, q_ref, qd_ref, qdd_ref, kp, kd, accel_extra=None, gamma_extra=None):
        """One cycle (:meth:`outcome`).

        Returns:
            (tau, saturated, status): the torques [N m] (zero off the scheme, zero where there is
            none), whether a clamp acted, and the law's status string (``ok``, ``near_singular``,
            ``singular`` or ``special``).
        """
        out = self.outcome(list(actuated), q, qd, q_ref, qd_ref, qdd_ref, kp, kd, accel_extra, gamma_extra)
        return out.tau, out.saturated, "special" if out.special else STATUS_NAMES[int(out.status)]
