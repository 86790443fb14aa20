"""The direct dynamics of any described pair: the joint accelerations that motor torques give
the closed chain, with the loop closed by a 6D constraint between the grasp frame (on the first
tip) and the second tip, solved by Pinocchio's constrained dynamics (``constraintDynamics``:
the KKT system M qdd - J_c^T lambda = tau - b, J_c qdd = -Jdot qd). The inverse of
model/pair_dynamics.py: its torques for a closed motion give back that motion's accelerations
(tests/dynamics/test_pair_direct_dynamics.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.model.arm_pair import ArmPair


@dataclass(frozen=True)
class PairAccelerations:
    """qdd: the joint accelerations [rad/s^2], description order; wrench: the constraint's
    wrench lambda [N, N m] in the grasp frame (Pinocchio's [force; torque])."""

    qdd: np.ndarray
    wrench: np.ndarray


class PairDirectDynamics:
    """The direct dynamics of ``pair`` on ``model`` (its own, or a grasp of it: ``with_grasp``)."""

    def __init__(self, pair: ArmPair, model: pin.Model | None = None):
        self.pair = pair
        self.model = model if model is not None else pair.model
        self.data = self.model.createData()
        grasp, second = self.model.frames[pair.grasp_frame], self.model.frames[pair.tip_frames[1]]
        closure = pin.RigidConstraintModel(
            pin.ContactType.CONTACT_6D,
            self.model,
            grasp.parentJoint,
            grasp.placement,
            second.parentJoint,
            second.placement,
            pin.ReferenceFrame.LOCAL,
        )
        self.constraints, self.constraint_data = [closure], [closure.createData()]
        pin.initConstraintDynamics(self.model, self.data, self.constraints, self.constraint_data)

    def accelerations(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> PairAccelerations:
        """The closed chain's accelerations under joint torques ``tau`` [N m] at (q, qd) [rad, rad/s].

        Args:
            q, qd: a closed state, description order.
            tau: every joint's torque (zero on the passive joints), description order.
        """
        v, effort = np.zeros(self.model.nv), np.zeros(self.model.nv)
        v[self.pair.v_index], effort[self.pair.v_index] = qd, tau
        a = pin.constraintDynamics(
            self.model, self.data, self.pair.to_pinocchio(q), v, effort, self.constraints, self.constraint_data
        )
        return PairAccelerations(np.asarray(a)[self.pair.v_index].copy(), np.asarray(self.data.lambda_c).copy())
