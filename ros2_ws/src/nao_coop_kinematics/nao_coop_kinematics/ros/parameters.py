"""Node parameters with descriptors and ranges, every change validated, and the
parameters several nodes share (the grasp, the stamp gate, the initial scheme)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.node import Node

from nao_coop_kinematics.actuation import parse_joint_set
from nao_coop_kinematics.runtime.scheme_follower import SchemeFollower
from nao_coop_kinematics.runtime.stamp_gate import StampGate
from nao_coop_kinematics.schemes import SchemeError, SchemeTable


def _listed(value: Any) -> Any:
    return list(value) if isinstance(value, (list, tuple)) or hasattr(value, "tolist") else value


class Parameters:
    """Declares parameters with descriptors, validates every change, reads them typed."""

    def __init__(self, node: Node):
        self.node = node
        self.checks: dict[str, Callable[[Any], str | None]] = {}
        # scalar values as last set: a cycle reads its gains without rclpy's lookup (0.9 us each);
        # the suite never undeclares a parameter
        self.scalars: dict[str, Any] = {}
        node.add_on_set_parameters_callback(self._on_set)
        node.add_post_set_parameters_callback(self._remember)

    def declare(
        self,
        name: str,
        default: Any,
        description: str,
        low: float | None = None,
        high: float | None = None,
        length: int | None = None,
        choices: Sequence[str] | None = None,
        read_only: bool = False,
    ) -> Any:
        """Declare a parameter and return its value; ValueError (exit 2) for a bad one.

        Args:
            name: the parameter's name.
            default: its default; also fixes its type.
            description: what it is, with its unit.
            low, high: the range (of every value, for a list).
            length: the length of a list parameter.
            choices: the accepted strings.
            read_only: fixed at start (a change would be accepted and ignored otherwise).

        Returns:
            The value (a list for array parameters).
        """
        descriptor = ParameterDescriptor(description=description, read_only=read_only)
        if low is not None and high is not None and isinstance(default, (int, float)) and not isinstance(default, bool):
            if isinstance(default, int):
                descriptor.integer_range = [IntegerRange(from_value=int(low), to_value=int(high), step=0)]
            else:
                descriptor.floating_point_range = [
                    FloatingPointRange(from_value=float(low), to_value=float(high), step=0.0)
                ]
        if choices is not None:
            descriptor.additional_constraints = f"one of: {', '.join(choices)}"

        def check(value: Any) -> str | None:
            if length is not None and len(value) != length:
                return f"{name}: expected {length} values, got {len(value)}"
            if isinstance(value, (list, tuple)) and not all(np.isfinite(v) for v in value if isinstance(v, float)):
                return f"{name}: values must be finite"
            if isinstance(value, float) and not np.isfinite(value):
                return f"{name}: must be finite"
            if choices is not None and value not in choices:
                return f"{name}: {value!r} is not one of {', '.join(choices)}"
            if low is not None and high is not None and isinstance(value, (list, tuple)):
                bad = [v for v in value if not low <= v <= high]
                if bad:
                    return f"{name}: values {bad} outside [{low}, {high}]"
            return None

        self.checks[name] = check
        try:
            self.node.declare_parameter(name, default, descriptor)
        except rclpy.exceptions.ParameterException as error:  # e.g. a params file with 31 for "31"
            raise ValueError(f"parameter {name}: {error}") from None
        value = self.node.get_parameter(name).value
        self._cache(name, value)
        problem = check(self.get(name))
        if problem:
            raise ValueError(f"parameter {problem}")
        return self.get(name)

    def get(self, name: str) -> Any:
        """The current value (a list for array parameters, a new one at each call)."""
        try:
            return self.scalars[name]
        except KeyError:
            return _listed(self.node.get_parameter(name).value)

    def _remember(self, parameters) -> None:
        for parameter in parameters:
            if parameter.name in self.checks:
                self._cache(parameter.name, parameter.value)

    def _cache(self, name: str, value: Any) -> None:
        if isinstance(value, (bool, int, float, str)):
            self.scalars[name] = value
        else:
            self.scalars.pop(name, None)

    def _on_set(self, parameters) -> SetParametersResult:
        for parameter in parameters:
            check = self.checks.get(parameter.name)
            if check is None:
                continue
            try:
                problem = check(_listed(parameter.value))
            except TypeError as error:
                problem = f"{parameter.name}: wrong type ({error})"
            if problem:
                return SetParametersResult(successful=False, reason=problem)
        return SetParametersResult(successful=True)


def declare_grasp(parameters: Parameters) -> tuple[list[float], float, list[float]]:
    """The shared grasp parameters (config/suite.yaml, section /**): (grasp_nao, object_mass, object_sides)."""
    grasp = parameters.declare(
        "grasp_nao",
        [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0],
        "grasp configuration, NAO's joint angles [rad]: defines the object frame 11",
        -3.2,
        3.2,
        length=10,
        read_only=True,
    )
    mass = parameters.declare("object_mass", 0.2, "mass of the grasped box [kg]", 0.0, 5.0, read_only=True)
    sides = parameters.declare(
        "object_sides", [0.1, 0.05, 0.05], "sides of the grasped box [m]", 0.0, 1.0, length=3, read_only=True
    )
    return grasp, mass, sides


def declare_executor(parameters: Parameters, default: str = "events") -> str:
    """The executor the node runs on (ros/executors.py): ``events`` or ``single_threaded``; and
    ``realtime_priority`` and ``niceness`` (off by default), which run_node applies before it spins."""
    from nao_coop_kinematics.ros.executors import EXECUTORS

    parameters.declare(
        "niceness",
        0,
        "nice value of the node's threads (ros/realtime.py), for nodes off the critical path: "
        "the scheduler serves the driver and controller first; 0: unchanged",
        0,
        19,
        read_only=True,
    )

    parameters.declare(
        "realtime_priority",
        0,
        "SCHED_FIFO priority of the node's threads, with memory locked (ros/realtime.py); 0: off",
        0,
        99,
        read_only=True,
    )
    return parameters.declare(
        "executor",
        default,
        "the rclpy executor: events (less CPU per message) or single_threaded (the classic one, to compare)",
        choices=EXECUTORS,
        read_only=True,
    )


def declare_batch_period(parameters: Parameters, default: float, high: float) -> float:
    """``batch_period``: a node off the control path takes its streams in one batch every this
    many seconds (ros/batched_streams.py), not one executor wake-up per message; 0: per message.

    Args:
        parameters: the node's parameters.
        default: the node's default [s].
        high: the longest period the node's buffers allow [s].

    Returns:
        The period [s].
    """
    return parameters.declare(
        "batch_period",
        default,
        "take the watched streams in one batch every this many seconds (steady time); 0: at each message [s]",
        0.0,
        high,
        read_only=True,
    )


def declare_model_armature(parameters: Parameters) -> bool:
    """Whether the controller's model includes the motors' rotor inertia (the plant always has it)."""
    return parameters.declare(
        "model_armature",
        True,
        "the controller's model includes the motors' rotor inertia "
        "(armature, config/nao_t14.yaml); false: armature unmodelled",
        read_only=True,
    )


def declare_stamp_gate(parameters: Parameters) -> StampGate:
    """The joint_states stamp gate, from ``max_input_age``."""
    age = parameters.declare(
        "max_input_age",
        0.25,
        "joint_states further than this from the node's clock (either way) are dropped as stale [s]",
        1e-3,
        3600.0,
        read_only=True,
    )
    return StampGate(age)


def declare_scheme_follower(parameters: Parameters, table: SchemeTable, joint_names: Sequence[str]) -> SchemeFollower:
    """The scheme follower, starting from ``initial_scheme`` (a mask or a Table 2 number)."""
    text = parameters.declare(
        "initial_scheme", "11100-00100", "scheme at start (mask or Table 2 number)", read_only=True
    )
    try:
        return SchemeFollower(table, parse_joint_set(table, text, joint_names))
    except SchemeError as error:
        raise ValueError(f"initial_scheme: {error}") from None
