"""The MuJoCo plant: the arms and the object integrated by MuJoCo, stepped like the exact one. Pure (no ROS).

State in MDH angles: MuJoCo's hinge ``qpos`` of joint j is theta_j (see
:mod:`nao_coop_dynamics.sim.mujoco.mujoco_model`); the object's free joint follows the hands through
the welds. A step of dt is cut into equal substeps of at most the configured timestep
(1 ms), the motor torque held over them (zero-order hold, as on the robot). Joints
without a live motor get no motor torque: only their damping, friction loss and limits act.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np
import pinocchio as pin

from nao_coop_dynamics.sim.mujoco.mujoco_config import MujocoSettings
from nao_coop_dynamics.sim.mujoco.mujoco_model import (
    OBJECT_BODY,
    PlantBuild,
    build_mujoco_model,
    hands_residual,
    link_body,
)
from nao_coop_dynamics.sim.plant import PlantMismatch, PlantStep, damping_torque, motor_torque
from nao_coop_kinematics.model.model import RIGHT_HAND_JOINT, GraspedObject, build_model, grasp_placement
from nao_coop_kinematics.model.robot_config import N_JOINTS, RobotConfig


class MujocoPlant:
    """The plant on MuJoCo (see the module docstring)."""

    engine = "mujoco"

    def __init__(
        self,
        config: RobotConfig,
        settings: MujocoSettings,
        q_grasp: np.ndarray,
        grasped: GraspedObject | None,
        actuated: Sequence[int],
        mismatch: PlantMismatch | None = None,
        losses: bool = True,
    ):
        """Args:
        config: the robot.
        settings: MuJoCo's numerics (mujoco.yaml).
        q_grasp: the grasp configuration (MDH), also the initial state.
        grasped: the object the controller is told about (the plant applies ``mismatch`` to it).
        actuated: the 0-based joints with a live motor at start.
        mismatch: plant-only changes.
        losses: armature, damping and friction loss from the config (False: none).
        """
        self.settings = settings
        self.mismatch = mismatch or PlantMismatch()
        self.closure_warn, self.closure_fail = settings.closure_warn, settings.closure_fail
        self.peak = config.peak_torque
        q_grasp = np.asarray(q_grasp, float)
        self.object = self.mismatch.true_object(grasped)
        self.model = build_mujoco_model(
            config,
            settings,
            PlantBuild(q_grasp, self.object, link_mass_scale=self.mismatch.link_mass_scale, losses=losses),
        )
        self.data = mujoco.MjData(self.model)
        self.grasp_5t10 = grasp_placement(build_model(config), q_grasp)
        self.hand_body = self.model.body(link_body(RIGHT_HAND_JOINT)).id
        self.object_body = self.model.body(OBJECT_BODY).id if self.object is not None else -1
        self.t = 0.0
        self.set_scheme(actuated)
        self.set_state(q_grasp, np.zeros(N_JOINTS))

    # ------------------------------------------------------------------ state
    @property
    def q(self) -> np.ndarray:
        return self.data.qpos[:N_JOINTS].copy()

    @property
    def qd(self) -> np.ndarray:
        return self.data.qvel[:N_JOINTS].copy()

    def set_state(self, q: np.ndarray, qd: np.ndarray) -> None:
        """Joints at (q, qd); the object where the right hand's weld holds it, moving with the hand."""
        data, model = self.data, self.model
        data.qpos[:N_JOINTS], data.qvel[:N_JOINTS] = q, qd
        data.qacc_warmstart[:] = 0.0
        if self.object is not None:
            mujoco.mj_kinematics(model, data)
            mujoco.mj_comPos(model, data)
            hand = pin.SE3(data.xmat[self.hand_body].reshape(3, 3).copy(), data.xpos[self.hand_body].copy())
            pose = hand * pin.SE3(np.eye(3), np.asarray(self.object.com, float))
            data.qpos[N_JOINTS : N_JOINTS + 3] = pose.translation
            quat = np.zeros(4)
            mujoco.mju_mat2Quat(quat, pose.rotation.reshape(9))
            data.qpos[N_JOINTS + 3 : N_JOINTS + 7] = quat
            # the object's velocity: that of the point of the hand at its centre of mass
            jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
            mujoco.mj_jac(model, data, jacp, jacr, pose.translation, self.hand_body)
            data.qvel[N_JOINTS:] = 0.0
            qvel = data.qvel.copy()
            linear, angular = jacp @ qvel, jacr @ qvel
            # free joint: linear velocity in world axes, angular velocity in the body's own axes
            data.qvel[N_JOINTS : N_JOINTS + 3] = linear
            data.qvel[N_JOINTS + 3 : N_JOINTS + 6] = pose.rotation.T @ angular
        mujoco.mj_forward(model, data)

    def set_scheme(self, actuated: Sequence[int]) -> None:
        self.live = np.zeros(N_JOINTS, bool)
        self.live[list(actuated)] = True

    # ------------------------------------------------------------------ stepping
    def residual(self) -> float:
        """The hands' closure residual at the current state (norm of log6, m and rad)."""
        mujoco.mj_kinematics(self.model, self.data)
        return hands_residual(self.model, self.data, self.grasp_5t10)

    def _substeps(self, dt: float, max_substep: float) -> int:
        if not dt > 0:
            raise ValueError(f"dt must be positive, got {dt}")
        return int(np.ceil(dt / min(max_substep, self.settings.timestep) - 1e-9))

    def _apply_push(self) -> None:
        if self.object_body < 0:
            return
        push = self.mismatch.push
        active = push is not None and push.active(self.data.time)
        # xfrc_applied: [force; torque] in world axes at the body's centre of mass
        self.data.xfrc_applied[self.object_body] = push.wrench if active else 0.0

    def _run(self, dt: float, max_substep: float, control) -> PlantStep:
        substeps = self._substeps(dt, max_substep)
        self.model.opt.timestep = dt / substeps
        unstable = self.data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number
        for _ in range(substeps):
            self.data.ctrl[:] = control()
            self._apply_push()
            mujoco.mj_step(self.model, self.data)
        self.t += dt
        self.data.time = self.t  # no drift of the sum of substeps
        applied = self.data.actuator_force[:N_JOINTS].copy()
        # MuJoCo resets a diverged simulation to its reference pose and warns: a failed step
        diverged = self.data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number != unstable
        residual = np.inf if diverged else self.residual()
        return PlantStep(q=self.q, qd=self.qd, tau=applied, residual=residual)

    def step(self, tau: np.ndarray, dt: float) -> PlantStep:
        command = motor_torque(tau, self.live, self.peak, self.t, self.mismatch.faults)
        return self._run(dt, self.settings.timestep, lambda: command)

    def step_free(self, dt: float, damping: float, max_substep: float) -> PlantStep:
        faults, t = self.mismatch.faults, self.t  # a faulty motor damps within its peak only

        def control() -> np.ndarray:
            return damping_torque(damping, self.data.qvel[:N_JOINTS], faults, t)

        return self._run(dt, max_substep, control)


def mujoco_plant(
    config: RobotConfig,
    q_grasp: np.ndarray,
    grasped: GraspedObject | None,
    actuated: Sequence[int],
    mismatch: PlantMismatch | None = None,
    *,
    settings: MujocoSettings,
    losses: bool = True,
) -> MujocoPlant:
    """:class:`MujocoPlant`; ``settings`` from :func:`nao_coop_dynamics.sim.mujoco.mujoco_io.load_mujoco_settings`."""
    return MujocoPlant(config, settings, q_grasp, grasped, actuated, mismatch, losses)
