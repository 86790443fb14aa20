"""The simulated driver's plant for a described robot (runtime/suite_robot.DescribedRobot): the
stepper of sim/stepper.py on the pair's exact engine (sim/pair_exact.py) or its MuJoCo model from
the URDF (sim/mujoco/pair_plant.py, with the URDF's joint losses), the arms at the description's
initial configuration, at rest. Pure (no ROS).

What NAO's stepper has and this one does not yet: the joint stops (a described robot's ranges
are its planner's), and the plant-only mismatch parameters (``plant_*``, ``push_*``): a driver
given one refuses to start, in one line, rather than run another plant than it says.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from nao_coop_dynamics.sim.faults import parse_motor_faults
from nao_coop_dynamics.sim.stepper import NO_LINES, Stepper
from nao_coop_kinematics.model.arm_pair import peak_torques
from nao_coop_kinematics.runtime.suite_robot import DescribedRobot


class PairStepper(Stepper):
    """:class:`~nao_coop_dynamics.sim.stepper.Stepper` for a described robot: the messages carry
    the URDF's angles and torques as they are, so a command is the motors' torque."""

    def __init__(self, plant, robot: DescribedRobot, rate: float, peak: np.ndarray):
        super().__init__(plant, None, None, rate, plant.q)
        self.robot, self.peak = robot, np.asarray(peak, dtype=float)

    def motor_torque(self, effort: np.ndarray, actuated: Sequence[int]) -> np.ndarray:
        """A command's torques on the ``actuated`` joints only, within the peak torques."""
        tau = np.zeros(self.robot.n)
        tau[list(actuated)] = np.asarray(effort, dtype=float)[list(actuated)]
        return np.clip(tau, -self.peak, self.peak)

    def stop_at_limits(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray, tuple]:
        return q, qd, NO_LINES  # no stops (the module docstring)


def unsupported_mismatch(values: Any) -> str | None:
    """The first plant-only parameter a described robot's driver cannot honour, or None."""
    v = values
    if v.plant_object_mass:
        return "plant_object_mass"
    if np.any(np.asarray(v.plant_com_offset, float) != 0.0):
        return "plant_com_offset"
    if v.plant_link_mass_scale != 1.0:
        return "plant_link_mass_scale"
    if v.push_time >= 0:
        return "push_time"
    return None


def pair_stepper(robot: DescribedRobot, values: Any, actuated: Sequence[int]) -> PairStepper:
    """The driver's plant for ``robot`` from its parameters (nodes/sim_driver.yaml: ``engine``,
    ``rate``, ``motor_faults``), the arms at the description's initial configuration, at rest.

    Raises:
        ValueError: a plant-only parameter this plant does not have (one line), or a bad fault.
    """
    v = values
    if (name := unsupported_mismatch(v)) is not None:
        raise ValueError(f"{name}: not available for a described robot ({robot.name}) yet: leave it at its default")
    pair, peak = robot.pair, peak_torques(robot.pair)
    faults = parse_motor_faults(getattr(v, "motor_faults", ()), robot.joint_names)
    if v.engine == "exact":
        from nao_coop_dynamics.sim.pair_exact import PairExactPlant

        plant = PairExactPlant(pair, pair.model, peak, actuated, faults)
    else:
        from nao_coop_dynamics.sim.mujoco.mujoco_io import load_mujoco_settings
        from nao_coop_dynamics.sim.mujoco.pair_plant import PairMujocoPlant

        plant = PairMujocoPlant(pair, pair.model, actuated, load_mujoco_settings(), True, peak, faults)
    plant.set_state(pair.q_initial, np.zeros(pair.n))
    return PairStepper(plant, robot, v.rate, peak)
