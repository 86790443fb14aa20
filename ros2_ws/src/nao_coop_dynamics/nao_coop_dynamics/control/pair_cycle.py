"""The controller's cycle for a described robot (runtime/suite_robot.DescribedRobot), as NAO's
compiled cycle reports it (kernel.ControlCycle): the law of control/pair_computed_torque.py,
compiled for a scheme of m motors and least power for a redundant set, with the URDF's friction
fed forward when asked. The integral is the node's (tracking_terms.IntegralAction: its Ki z
comes in the reference's accelerations), and the gains are live, passed at each cycle.
"""

from __future__ import annotations

import numpy as np

from nao_coop_dynamics.control.pair_computed_torque import PairComputedTorque, joint_friction
from nao_coop_dynamics.control.pair_control_kernel import STATUS_NAMES
from nao_coop_dynamics.control.tracking_terms import friction_feedforward
from nao_coop_dynamics.kernel import ControlCycle
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_kinematics.closure.pair_closure import PairClosure
from nao_coop_kinematics.model.arm_pair import peak_torques


class PairCycle:
    """The cycle of ``robot`` (its model: the description's object held).

    Args:
        robot: the described robot.
        friction_feedforward: feed the URDF's ``<dynamics damping friction>`` forward.
    """

    def __init__(self, robot, friction_feedforward: bool):
        pair = robot.pair
        self.peak = peak_torques(pair)
        friction = joint_friction(pair) if friction_feedforward else None
        dynamics, closure = PairDynamics(pair), PairClosure(pair)
        self.law = PairComputedTorque(dynamics, closure, 0.0, 0.0, self.peak, robot.m, friction, compiled=True)
        self.m, self.sets = robot.m, {}  # a scheme's joints as the compiled call takes them, per set

    def cycle(self, q, qd, reference, joint_set, kp: float, kd: float) -> ControlCycle:
        """One cycle at the measured (q, qd) for ``reference`` (q, qd, qdd) under ``joint_set``."""
        law, actuated = self.law, joint_set.joints
        if len(actuated) == self.m:  # a scheme: the compiled cycle alone (the law's integral is the node's)
            if (joints := self.sets.get(actuated)) is None:
                joints = self.sets[actuated] = list(actuated)
            q_ref, qd_ref, qdd_ref = reference
            extra = None if law.friction is None else friction_feedforward(*law.friction, qd, qd_ref)
            out = law.kernel.outcome(joints, q, qd, q_ref, qd_ref, qdd_ref, kp, kd, None, extra)
            # the square route's "special" is the law's "singular" (no torque either way)
            status = "singular" if out.special else STATUS_NAMES[int(out.status)]
            return ControlCycle(out.tau, out.clamped, out.tracking_error, status, np.nan)
        law.kp, law.kd = kp, kd
        q_ref, qd_ref, qdd_ref = reference
        command = law.command(actuated, q, qd, q_ref, qd_ref, qdd_ref)
        a = list(actuated)
        saturated = np.zeros(len(q), dtype=bool)
        if command.saturated:  # a clamped torque is the peak exactly
            saturated[a] = np.abs(command.tau[a]) == self.peak[a]
        error = float(np.linalg.norm(q_ref[a] - q[a]))
        status = "singular" if command.status == "special" else command.status
        return ControlCycle(tau=command.tau, saturated=saturated, tracking_error=error, status=status, sigma=np.nan)
