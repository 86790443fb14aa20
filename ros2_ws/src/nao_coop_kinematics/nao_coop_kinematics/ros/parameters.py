"""Node parameters declared from their schema (``nodes/<node>.yaml``,
runtime/parameter_schema.py) with descriptors and ranges, every change validated, and the
scheme follower of the shared ``initial_scheme``."""

from __future__ import annotations

import pathlib
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.node import Node

from nao_coop_kinematics.actuation import parse_joint_set
from nao_coop_kinematics.runtime.parameter_schema import (
    ParameterSpec,
    ResolvedSchema,
    Robot,
    load_schema,
    node_schema_file,
)
from nao_coop_kinematics.runtime.scheme_follower import SchemeFollower
from nao_coop_kinematics.schemes import SchemeError, SchemeTable

TYPE_OF = {bool: "bool", int: "int", float: "double", str: "string"}


def _listed(value: Any) -> Any:
    return list(value) if isinstance(value, (list, tuple)) or hasattr(value, "tolist") else value


def descriptor(spec: ParameterSpec) -> ParameterDescriptor:
    """The ROS descriptor of a parameter: description, read-only, range, constraints in words."""
    out = ParameterDescriptor(description=spec.description, read_only=spec.read_only)
    if spec.low is not None and not spec.is_array:
        if spec.type == "int":
            out.integer_range = [IntegerRange(from_value=int(spec.low), to_value=int(spec.high), step=0)]
        elif spec.type == "double":
            low, high = float(spec.low), float(spec.high)
            out.floating_point_range = [FloatingPointRange(from_value=low, to_value=high, step=0.0)]
    out.additional_constraints = spec.constraints
    return out


class Parameters:
    """Declares parameters with descriptors, validates every change, reads them typed."""

    def __init__(self, node: Node):
        self.node = node
        self.checks: dict[str, Callable[[Any], str | None]] = {}
        # scalar values as last set: a cycle reads its gains without rclpy's lookup (0.9 us each);
        # the suite never undeclares a parameter
        self.scalars: dict[str, Any] = {}
        self.schema: ResolvedSchema | None = None  # the node's, once declare_node resolved it
        self.early: set[str] = set()  # declared before the node's schema (declare_robot)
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
        """Declare one parameter given by hand (a node's come from its schema: :meth:`declare_schema`).

        Args:
            name: the parameter's name.
            default: its default; also fixes its type.
            description: what it is, with its unit.
            low, high: the range (of every value, for a list).
            length: the length of a list parameter.
            choices: the accepted strings.
            read_only: fixed at start (a change would be accepted and ignored otherwise).

        Returns:
            The value (a list for array parameters); ValueError (exit 2) for a bad one.
        """
        first = default[0] if isinstance(default, (list, tuple)) and default else default
        kind = TYPE_OF[type(first)] + ("_array" if isinstance(default, (list, tuple)) else "")
        words = ", ".join(choices) if choices is not None else ""
        spec = ParameterSpec(
            name=name,
            type=kind,
            default=_listed(default),
            description=description,
            read_only=read_only,
            low=low if high is not None else None,
            high=high if low is not None else None,
            size=length,
            choices=tuple(choices) if choices is not None else None,
            constraints=f"one of: {words}" if words else "",
        )
        return self.declare_spec(spec)

    def declare_spec(self, spec: ParameterSpec) -> Any:
        """Declare a parameter of a schema and return its value; ValueError (exit 2) for a bad one.
        ``robot``, declared first by :meth:`declare_robot`, keeps its value."""
        if spec.name in self.early:
            return self.get(spec.name)
        self.checks[spec.name] = spec.check
        try:
            self.node.declare_parameter(spec.name, spec.default, descriptor(spec))
        except rclpy.exceptions.ParameterException as error:  # e.g. a params file with 31 for "31"
            raise ValueError(f"parameter {spec.name}: {error}") from None
        self._cache(spec.name, self.node.get_parameter(spec.name).value)
        problem = spec.check(self.get(spec.name))
        if problem:
            raise ValueError(f"parameter {problem}")
        return self.get(spec.name)

    def declare_schema(self, schema: ResolvedSchema) -> Any:
        """Declare every parameter of a resolved schema, in its order.

        Returns:
            The node's frozen values at start (``schema.values_type``); the live ones of the
            parameters that are not read-only are :meth:`get`'s.
        """
        return schema.values({spec.name: self.declare_spec(spec) for spec in schema.parameters})

    def declare_node(
        self, node_file: str | pathlib.Path, robot: Robot | None = None, defaults: Mapping[str, Any] | None = None
    ) -> Any:
        """Declare the parameters of the schema beside a node's module (``nodes/x.py`` -> ``nodes/x.yaml``).

        Args:
            node_file: the node module's ``__file__``.
            robot: the robot quantities the schema names (runtime.parameter_schema.robot_quantities).
            defaults: the defaults the node's code gives, for parameters whose schema has none.

        Returns:
            The node's frozen values at start.
        """
        self.schema = load_schema(node_schema_file(node_file)).resolve(robot, defaults)
        return self.declare_schema(self.schema)

    def declare_robot(self, node_file: str | pathlib.Path):
        """Declare the node's ``robot`` and load it, before the parameters that name its quantities.

        Returns:
            The robot (runtime/suite_robot.py: NAO's, or a described one); ValueError (exit 2) with
            one line when the description cannot be loaded.
        """
        from nao_coop_kinematics.model.robot_config import ConfigError
        from nao_coop_kinematics.runtime.suite_robot import load_suite_robot

        name = self.declare_spec(load_schema(node_schema_file(node_file)).resolve_one("robot"))
        self.early.add("robot")
        try:
            return load_suite_robot(name)
        except ConfigError as error:
            raise ValueError(f"parameter robot: {error}") from None

    def refuse_nao_only(self, values: Any, robot_name: str) -> None:
        """For a described robot: NAO's own parameters (parameter_schema.NAO_ONLY) set away from
        their defaults are refused at start (ValueError, exit 2), and any later change to one in
        one line, rather than ignored."""
        from nao_coop_kinematics.runtime.parameter_schema import NAO_ONLY, changed_nao_only

        reason = f"NAO's; {robot_name} takes it from its description (or has none yet: docs/nodes.md)"
        if changed := changed_nao_only(self.schema, values):
            raise ValueError(f"parameter {changed[0]}: {reason}")
        for name in NAO_ONLY:
            if name in self.checks:
                self.checks[name] = lambda value, name=name: f"{name}: {reason}"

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


def initial_scheme_follower(parameters: Parameters, table: SchemeTable, joint_names: Sequence[str]) -> SchemeFollower:
    """The scheme follower, starting from the declared ``initial_scheme`` (a mask or a Table 2 number)."""
    try:
        return SchemeFollower(table, parse_joint_set(table, parameters.get("initial_scheme"), joint_names))
    except SchemeError as error:
        raise ValueError(f"initial_scheme: {error}") from None


def robot_scheme_follower(parameters: Parameters, robot) -> SchemeFollower:
    """The scheme follower of a node's robot (runtime/suite_robot.py), from the declared
    ``initial_scheme``: NAO's (a mask or a Table 2 number, :func:`initial_scheme_follower`) or a
    described robot's (a mask of its joints or their names, its own sets)."""
    from nao_coop_kinematics.runtime.suite_robot import NaoRobot

    if isinstance(robot, NaoRobot):
        return initial_scheme_follower(parameters, robot.table, robot.config.joint_names)
    try:
        initial = robot.parse(parameters.get("initial_scheme"))
    except SchemeError as error:
        raise ValueError(f"initial_scheme: {error}") from None
    return SchemeFollower(None, initial, parse=robot.parse, m=robot.m)
