"""The controller node's parts for its robot (nodes/controller.py): the law and its model, the
scheme followed, the friction fed forward, the fault loop and the motors' heat model. NAO's
run the compiled kernel with redundant actuation, fault detection and heat; a described pair's
run its own law (control/pair_cycle.py), with no fault loop or heat model yet."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from nao_coop_dynamics.control.pair_cycle import PairCycle
from nao_coop_dynamics.kernel import Kernel
from nao_coop_dynamics.model.suite import suite_dynamics, suite_redundant_dynamics
from nao_coop_dynamics.runtime.fault_loop import NoFaultLoop, suite_fault_loop
from nao_coop_dynamics.runtime.motor_temperatures import MotorTemperatures
from nao_coop_kinematics.ros.parameters import Parameters, robot_scheme_follower
from nao_coop_kinematics.runtime.suite_robot import NaoRobot


@dataclass
class ControllerParts:
    """What the controller node keeps as its attributes (their names are the node's)."""

    config: Any  # the message adapters' robot: NAO's RobotConfig, or the described robot itself
    table: Any  # Table 2 (None for a described robot)
    follower: Any
    law: PairCycle | None  # a described pair's law (None: NAO's kernel or redundant cycle)
    kernel: Kernel | None
    dynamics: Any
    redundant: Any
    friction: tuple | None  # NAO's joint losses fed forward (a pair's law feeds its own)
    temperatures: MotorTemperatures | None
    faults: Any


def controller_parts(robot, values, parameters: Parameters, say: Callable[[str], None]) -> ControllerParts:
    """The parts for ``robot`` (runtime/suite_robot.py) at the node's start.

    Args:
        robot: NAO's or a described pair.
        values: the node's parameters at start (nodes/controller.yaml).
        parameters: the node's parameters (the live ``fallback_margin``; a described robot's
            NAO-only knobs refused).
        say: an INFO line (what a described robot's controller does not do yet).
    """
    v, follower = values, robot_scheme_follower(parameters, robot)
    if not isinstance(robot, NaoRobot):
        parameters.refuse_nao_only(v, robot.name)
        law = PairCycle(robot, v.friction_feedforward)
        say(f"controller: {robot.name} ({robot.fingerprint}): no fault detection or heat model yet")
        return ControllerParts(robot, None, follower, law, None, None, None, None, None, NoFaultLoop(law.peak))
    c = robot.config
    dynamics = suite_dynamics(c, v.grasp_nao, v.object_mass, v.object_sides, v.model_armature)
    # the cycle's numerics in one compiled call (control.computed_torque: its reference, test_kernel.py)
    kernel = Kernel(dynamics.model)
    redundant = suite_redundant_dynamics(c, v.grasp_nao, v.object_mass, v.object_sides, dynamics)
    # a plant with joint losses: the description's fed forward, an integral for what is not
    friction = (c.damping, c.friction_loss) if v.friction_feedforward else None
    temperatures = MotorTemperatures.of_suite(c, v.thermal_file, v.stale_cycles / v.rate)
    margin = lambda: parameters.get("fallback_margin")  # noqa: E731 - live, read at each table
    faults = suite_fault_loop(c, dynamics, redundant, v, margin)
    return ControllerParts(c, robot.table, follower, None, kernel, dynamics, redundant, friction, temperatures, faults)
