"""The exact engine: the project's own KKT dynamics, the model the controller is derived from
(RK4 + projection onto the closure; residual ~1e-12). Pure (no ROS)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from nao_coop_dynamics.kernel import Kernel
from nao_coop_dynamics.model.clidm import PassiveFriction
from nao_coop_dynamics.model.controller_model import with_armature
from nao_coop_dynamics.sim.faults import MotorFault
from nao_coop_dynamics.sim.plant import (
    EXACT_CLOSURE_FAIL,
    EXACT_CLOSURE_WARN,
    PlantMismatch,
    PlantStep,
    damping_torque,
    motor_torque,
)
from nao_coop_kinematics.model.model import GraspedObject, build_model, with_grasp
from nao_coop_kinematics.model.robot_config import N_JOINTS, RobotConfig


class ExactPlant:
    """Today's plant: the KKT dynamics of the grasped Pinocchio model, RK4 + projection."""

    engine = "exact"
    closure_warn = EXACT_CLOSURE_WARN
    closure_fail = EXACT_CLOSURE_FAIL

    def __init__(
        self,
        model: pin.Model,
        q: np.ndarray,
        peak: np.ndarray,
        actuated: Sequence[int],
        passive_friction: PassiveFriction | None = None,
        faults: Sequence[MotorFault] = (),
    ):
        """Args:
        model: the grasped model (object on link 5, frame mdh_11), as the plant has it.
        q: the initial closed configuration (the grasp), MDH.
        peak: the motors' peak torques (10,).
        actuated: the 0-based joints with a live motor.
        passive_friction: friction of the joints without a live motor.
        faults: motor faults to inject (none by default).
        """
        self.model = model
        self.kernel = Kernel(model)
        self.peak = np.asarray(peak, float)
        self.friction = passive_friction or PassiveFriction()
        self.faults = tuple(faults)
        self.q, self.qd, self.t = np.array(q, float), np.zeros(N_JOINTS), 0.0
        self.set_scheme(actuated)

    def set_state(self, q: np.ndarray, qd: np.ndarray) -> None:
        self.q, self.qd = np.array(q, float), np.array(qd, float)

    def set_scheme(self, actuated: Sequence[int]) -> None:
        self.live = np.zeros(N_JOINTS, bool)
        self.live[list(actuated)] = True
        self.passive = ~self.live

    def _advance(self, q, qd, tau, dt):
        try:
            # RK4 + projection compiled (direct.ClosedChainDynamics.step is the reference it is tested against)
            return self.kernel.step(q, qd, tau, dt, self.passive, self.friction)
        except np.linalg.LinAlgError:  # a singular KKT system: the chain at a constraint singularity
            return q, qd, np.inf

    def step(self, tau: np.ndarray, dt: float) -> PlantStep:
        applied = motor_torque(tau, self.live, self.peak, self.t, self.faults)
        q, qd, residual = self._advance(self.q, self.qd, applied, dt)
        self.q, self.qd, self.t = q, qd, self.t + dt
        return PlantStep(q=q, qd=qd, tau=applied, residual=float(residual))

    def step_free(self, dt: float, damping: float, max_substep: float) -> PlantStep:
        q, qd, residual, t = self.q, self.qd, 0.0, self.t
        substeps = int(np.ceil(dt / max_substep - 1e-9))
        for _ in range(substeps):
            q, qd, residual = self._advance(q, qd, self._damping(damping, qd, t), dt / substeps)
        self.q, self.qd, self.t = q, qd, self.t + dt
        return PlantStep(q=q, qd=qd, tau=self._damping(damping, qd, t), residual=float(residual))

    def _damping(self, damping: float, qd: np.ndarray, t: float) -> np.ndarray:
        return damping_torque(damping, qd, self.faults, t)


def exact_plant(
    config: RobotConfig,
    q_grasp: np.ndarray,
    grasped: GraspedObject | None,
    actuated: Sequence[int],
    mismatch: PlantMismatch | None = None,
    armature: bool = True,
    passive_friction: PassiveFriction | None = None,
) -> ExactPlant:
    """The exact engine on the plant's own object and links (``mismatch``; a push is not
    supported by this engine), with the configured rotor inertia unless ``armature`` is False."""
    mismatch = mismatch or PlantMismatch()
    if mismatch.push is not None:
        raise ValueError("the exact engine takes no push: use engine mujoco")
    base = build_model(config)
    if mismatch.link_mass_scale != 1.0:
        for j in range(1, base.njoints):
            base.inertias[j] = pin.Inertia(
                base.inertias[j].mass * mismatch.link_mass_scale,
                base.inertias[j].lever,
                base.inertias[j].inertia * mismatch.link_mass_scale,
            )
    model = with_grasp(base, q_grasp, mismatch.true_object(grasped))
    if armature:
        model = with_armature(model, config.armature)
    return ExactPlant(model, q_grasp, config.peak_torque, actuated, passive_friction, mismatch.faults)
