"""The simulated driver's plant at its fixed rate: a step under a command or under damping alone,
NAO's joint stops, simulated time. Pure (no ROS): the lines worth logging are returned."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np

from nao_coop_dynamics.model.clidm import PassiveFriction
from nao_coop_dynamics.model.suite import grasped_suite_model, suite_object
from nao_coop_dynamics.sim.engines import make_plant
from nao_coop_dynamics.sim.faults import parse_motor_faults
from nao_coop_dynamics.sim.mujoco.mujoco_io import load_mujoco_settings
from nao_coop_dynamics.sim.plant import Plant, PlantMismatch, Push
from nao_coop_dynamics.sim.plant import advance as advance_plant
from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.closure.joint_limits import apply_stops
from nao_coop_kinematics.model.robot_config import N_JOINTS, RobotConfig
from nao_coop_kinematics.runtime.edges import Edge, EdgeDetector

NO_LINES: tuple[tuple[bool, str, str], ...] = ()


class StepReport(NamedTuple):
    """A step's verdict (``"ok"``, ``"closure_warning"`` or ``"failed"``: the state held at rest),
    the closure residual after it, and its log lines: (a warning, not an event; kind; message)."""

    verdict: str
    residual: float
    lines: tuple[tuple[bool, str, str], ...]


class Stepper:
    """The arms stepped ``1 / rate`` at a time; simulated time is the step count.

    Args:
        plant: the engine.
        chain: the closed chain, for the joint stops of the exact engine (MuJoCo has limits of its own).
        config: the robot (its joint names and ranges).
        rate: steps per second [Hz].
        q: the state at start (MDH angles, at rest).
    """

    def __init__(self, plant: Plant, chain: ClosedChain, config: RobotConfig, rate: float, q: np.ndarray):
        self.plant, self.chain, self.config, self.rate = plant, chain, config, rate
        self.q, self.qd = q, np.zeros(len(q))
        self.last_effort = np.zeros(len(q))  # the torque the motors applied at the last step
        self.step_count = 0
        self.stops = EdgeDetector()

    @property
    def t(self) -> float:
        """Simulated time: a step count, so that stamps are exact multiples of the step."""
        return self.step_count / self.rate

    def step(
        self, tau: np.ndarray | None, damping: float, free_substep: float, runaway_speed: float, joint_stops: bool
    ) -> StepReport:
        """One step under the commanded torque ``tau`` (MDH), or, when it is None, under joint
        damping alone in substeps of at most ``free_substep`` (the damping follows the velocity).

        Args:
            tau: the motor torques, or None.
            damping: the joint damping without a command [N m s/rad].
            free_substep: the longest substep without a command [s].
            runaway_speed: a joint faster than this is a failed step [rad/s].
            joint_stops: hold a joint at the end of NAO's range (exact engine).

        Returns:
            The step's verdict and lines.
        """
        step, verdict = advance_plant(self.plant, tau, 1.0 / self.rate, damping, free_substep, runaway_speed)
        q, qd, lines = step.q, step.qd, NO_LINES
        if verdict == "failed":
            # a singular KKT system (the chain at a constraint singularity) or a blow-up: the
            # plant kept the last state, at rest
            lines = ((True, "integration", f"step failed (closure residual {step.residual:.2e}): state held at rest"),)
        else:
            if verdict == "closure_warning":
                message = f"closure residual {step.residual:.2e} after the step ({self.plant.engine})"
                lines = ((True, "closure", message),)
            if self.plant.engine == "exact":  # MuJoCo has the joint ranges as limits of its own
                if joint_stops:
                    q, qd, stop = self.stop_at_limits(q, qd)
                    lines += stop
                self.plant.set_state(q, qd)
        self.q, self.qd = q, qd
        self.last_effort = -damping * qd if tau is None else step.tau  # no command: the damping alone
        self.step_count += 1
        return StepReport(verdict, step.residual, lines)

    def motor_torque(self, effort_nao: np.ndarray, actuated: Sequence[int]) -> np.ndarray:
        """A command's torques (NAO's signs, every joint) as the motors apply them: MDH signs, on
        the ``actuated`` joints only (the passive ones carry no motor torque), within the peak torque."""
        tau = np.zeros(N_JOINTS)
        tau[actuated] = self.config.rate_from_nao(effort_nao)[actuated]
        return np.clip(tau, -self.config.peak_torque, self.config.peak_torque)

    def stop_at_limits(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray, tuple]:
        """NAO's joint ranges as stops, with a line at each onset and release."""
        c = self.config
        result = apply_stops(self.chain, q, qd, c.lower_mdh, c.upper_mdh)
        edge = self.stops.update(bool(result.stopped.any()))
        if edge == Edge.ONSET:
            names = ", ".join(n for n, s in zip(c.joint_names, result.stopped) if s)
            return result.q, result.qd, ((True, "joint_stop", f"{names} at the end of NAO's range: held at the stop"),)
        if edge == Edge.CLEAR:
            return result.q, result.qd, ((False, "joint_stop_clear", "every joint within its range again"),)
        return result.q, result.qd, NO_LINES


def plant_mismatch(values: Any, joint_names: Sequence[str] = ()) -> PlantMismatch:
    """What the arms really are, not what the controller is told: from the driver's parameters
    (nodes/sim_driver.yaml: ``plant_*``, ``push_*``, ``motor_faults``, whose joints are named by
    ``joint_names``)."""
    v = values
    push = Push(v.push_time, v.push_duration, np.asarray(v.push_wrench, float)) if v.push_time >= 0 else None
    return PlantMismatch(
        object_mass=v.plant_object_mass or None,
        com_offset=np.asarray(v.plant_com_offset, float),
        link_mass_scale=v.plant_link_mass_scale,
        push=push,
        faults=parse_motor_faults(getattr(v, "motor_faults", ()), joint_names),
    )


def suite_stepper(config: RobotConfig, values: Any, actuated: Sequence[int]) -> Stepper:
    """The driver's plant from its parameters: the arms at the grasp, at rest.

    Args:
        config: the robot.
        values: the driver's parameters at start (nodes/sim_driver.yaml): the object (``grasp_nao``,
            ``object_mass``, ``object_sides``), ``engine``, ``passive_viscous_friction``, ``rate``
            and the plant's mismatch.
        actuated: the 0-based joints with a live motor at start.
    """
    v = values
    grasp, mass, sides = v.grasp_nao, v.object_mass, v.object_sides
    model, q = grasped_suite_model(config, grasp, mass, sides)
    grasped, q_grasp = suite_object(config, grasp, mass, sides)
    options = (
        {"passive_friction": PassiveFriction(viscous=v.passive_viscous_friction)}
        if v.engine == "exact"
        else {"settings": load_mujoco_settings()}
    )
    plant = make_plant(v.engine, config, q_grasp, grasped, actuated, plant_mismatch(v, config.joint_names), **options)
    return Stepper(plant, ClosedChain(model), config, v.rate, q)
