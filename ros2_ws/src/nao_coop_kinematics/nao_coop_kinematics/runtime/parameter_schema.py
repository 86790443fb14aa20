"""A node's parameters declared in YAML, in generate_parameter_library's format. Pure.

A schema file (``nodes/<node>.yaml``) has one root key, the node's name, over its parameters;
each parameter is a mapping with ``type`` (``bool``, ``int``, ``double``, ``string`` or one of
their ``_array`` forms), ``default_value``, ``description``, ``read_only`` and ``validation``
(``bounds<>``, ``element_bounds<>``, ``fixed_size<>``, ``one_of<>``, and
``nao_coop::actuation_scheme``: a mask or a Table 2 number of the robot), as
generate_parameter_library reads them. Two extensions, which :meth:`ResolvedSchema.generate_parameter_library`
expands away so that a full ROS install can feed its output to that library:

- ``__include: [name, {name: {field: override}}]`` takes parameters of the shared schema
  (``nodes/shared.yaml``), in that place, a node's overrides (its default, its range) merged in;
- a size, a bound or a default may name a robot quantity (:func:`robot_quantities`:
  ``n_joints``, ``arm_joints``, ``dof``), and an array default may be ``{fill: v, size: q}``:
  resolved from the robot's config when the node declares its parameters.

From a resolved schema: each parameter's check (:meth:`ParameterSpec.check`), the node's
typed, frozen values (:attr:`ResolvedSchema.values_type`, built at load time from the YAML:
nothing to keep in sync, and the sizes are the robot's), and the generated YAML.
"""

from __future__ import annotations

import dataclasses
import math
import pathlib
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import yaml

from nao_coop_kinematics.actuation import DOF, parse_joint_set
from nao_coop_kinematics.model.robot_config import ConfigError, RobotConfig
from nao_coop_kinematics.schemes import SchemeError, SchemeTable

SHARED_SCHEMA = pathlib.Path(__file__).resolve().parents[1] / "nodes" / "shared.yaml"
INCLUDE = "__include"
SCHEME_VALIDATOR = "nao_coop::actuation_scheme"
SCALARS: dict[str, type] = {"bool": bool, "int": int, "double": float, "string": str}
TYPES = {**SCALARS, **{f"{name}_array": kind for name, kind in SCALARS.items()}}
VALIDATORS = ("bounds<>", "element_bounds<>", "fixed_size<>", "one_of<>", SCHEME_VALIDATOR)
FIELDS = ("type", "default_value", "description", "read_only", "validation", "additional_constraints")
KIND_WORDS = {"bool": "true or false", "int": "an integer", "double": "a number", "string": "a string"}
LIST_WORDS = {"bool": "true/false values", "int": "integers", "double": "numbers", "string": "strings"}


class SchemaError(ConfigError):
    """A schema file that is wrong: one line naming the file and the parameter."""


@dataclasses.dataclass(frozen=True)
class Robot:
    """What a schema's sizes, bounds and defaults may name, and the robot's scheme check.

    Args:
        quantities: robot quantity -> its value (``n_joints``: 10 for NAO).
        check_scheme: the problem with an actuation scheme's text, or None; None: unchecked.
        defaults: the robot's own defaults, over the schema's (a described robot's
            ``initial_scheme``: NAO's mask means nothing to it).
    """

    quantities: Mapping[str, int]
    check_scheme: Callable[[str], str | None] | None = None
    defaults: Mapping[str, Any] = dataclasses.field(default_factory=dict)


def robot_quantities(config: RobotConfig, table: SchemeTable | None = None) -> Robot:
    """The robot quantities of a config: its joint count, an arm's, the closed chain's DoF.

    Args:
        config: the robot.
        table: Table 2, to check ``nao_coop::actuation_scheme`` parameters; None: unchecked.

    Returns:
        The :class:`Robot` a schema resolves against.
    """
    n_joints = len(config.mdh)

    def check_scheme(text: str) -> str | None:
        try:
            parse_joint_set(table, text, config.joint_names)
        except SchemeError as error:
            return str(error)
        return None

    return Robot(
        {"n_joints": n_joints, "arm_joints": n_joints // 2, "dof": DOF}, check_scheme if table is not None else None
    )


# NAO's own knobs: a described robot takes its grasp and object from its description, and its
# controller has no fault loop, heat model or internal-wrench distribution yet
NAO_ONLY = (
    "grasp_nao",
    "object_mass",
    "object_sides",
    "model_armature",
    "passive_viscous_friction",
    "internal_target",
    "squeeze",
    "internal_wrench_target",
    "motor_weights",
    "fault_detection",
    "fault_threshold",
    "fallback_margin",
    "fallback_period",
    "thermal_file",
    "thermal_warning_margin",
)


def suite_quantities(robot: Any) -> Robot:
    """The robot quantities of a node's robot (runtime/suite_robot.py): NAO's
    (:func:`robot_quantities`) or a described one's (:func:`described_quantities`)."""
    from nao_coop_kinematics.runtime.suite_robot import NaoRobot, default_scheme

    if isinstance(robot, NaoRobot):
        return robot_quantities(robot.config, robot.table)
    return described_quantities(robot, default_scheme(robot))


def changed_nao_only(schema: ResolvedSchema, values: Any) -> list[str]:
    """The parameters of :data:`NAO_ONLY` the node has and that were set away from their default."""
    defaults = schema.defaults()
    return [n for n in NAO_ONLY if hasattr(values, n) and getattr(values, n) != getattr(defaults, n)]


DEMO_AMPLITUDE = 0.15  # [rad] a described robot's demo: its largest joint's move at the turn


def described_quantities(robot: Any, initial_scheme: str) -> Robot:
    """The robot quantities of a described robot (runtime/suite_robot.DescribedRobot): its joints,
    its first arm's, its mobility; its masks checked by its own parse; its defaults: its
    ``initial_scheme``, for the size of ``grasp_nao`` (NAO's, unused here) its initial
    configuration, and ``demo_offsets`` along its first closed motion there, the largest joint
    moving :data:`DEMO_AMPLITUDE` (planning/pair_demo_path.demo_step).

    Args:
        robot: the described robot.
        initial_scheme: its default ``initial_scheme`` (e.g. its census' first admissible scheme).
    """

    def check_scheme(text: str) -> str | None:
        try:
            robot.parse(text)
        except SchemeError as error:
            return str(error)
        return None

    from nao_coop_kinematics.planning.pair_demo_path import demo_step

    quantities = {"n_joints": robot.n, "arm_joints": robot.n_first, "dof": robot.m}
    try:
        offsets = demo_step(robot.pair, robot.parse(initial_scheme).joints, DEMO_AMPLITUDE)
    except SchemeError:  # check_scheme refuses it with the reason: no demo to size
        offsets = [0.0] * robot.m
    defaults = {
        "initial_scheme": initial_scheme,
        "grasp_nao": [float(v) for v in robot.pair.q_initial],
        "demo_offsets": [float(v) for v in offsets],
    }
    return Robot(quantities, check_scheme, defaults)


def _g(value: Any) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


@dataclasses.dataclass(frozen=True)
class ParameterSpec:
    """One parameter, resolved for a robot: what to declare and how to check a value.

    Args:
        name: the parameter's name.
        type: its generate_parameter_library type (``double``, ``int_array``, ...).
        default: its default (a list for arrays).
        description: what it is, with its unit.
        read_only: fixed at start.
        low, high: the range of the value, or of every element of an array.
        size: the length of an array.
        choices: the accepted values.
        scheme: the value is an actuation scheme of the robot, checked by ``check_scheme``.
        check_scheme: see :class:`Robot`.
        constraints: the checks in words, robot quantities named (for the descriptor and the docs).
        default_from_node: the default is the node's code's, the schema gives none.
    """

    name: str
    type: str
    default: Any
    description: str = ""
    read_only: bool = False
    low: float | None = None
    high: float | None = None
    size: int | None = None
    choices: tuple | None = None
    scheme: bool = False
    check_scheme: Callable[[str], str | None] | None = dataclasses.field(default=None, compare=False, repr=False)
    constraints: str = ""
    default_from_node: bool = False

    @property
    def is_array(self) -> bool:
        return self.type.endswith("_array")

    @property
    def element(self) -> str:
        """The scalar type (of the elements, for an array)."""
        return self.type.removesuffix("_array")

    @property
    def python_type(self) -> Any:
        kind = SCALARS[self.element]
        return tuple[kind, ...] if self.is_array else kind

    def check(self, value: Any) -> str | None:
        """The problem with a value of the right type (as rclpy holds it), or None.

        Args:
            value: the value; a list or tuple for an array.

        Returns:
            One line naming the parameter and what is wrong.
        """
        values = list(value) if self.is_array else [value]
        if self.is_array and self.size is not None and len(values) != self.size:
            return f"{self.name}: expected {self.size} values, got {len(values)}"
        for v in values:
            if isinstance(v, float) and not math.isfinite(v):
                return f"{self.name}: {v!r} is not finite"
            if self.choices is not None and v not in self.choices:
                return f"{self.name}: {v!r} is not one of {', '.join(map(str, self.choices))}"
            if self.low is not None and self.high is not None and not self.low <= v <= self.high:
                return f"{self.name}: {_g(v)} is outside [{_g(self.low)}, {_g(self.high)}]"
            if self.scheme and self.check_scheme is not None:
                problem = self.check_scheme(v)
                if problem:
                    return f"{self.name}: {problem}"
        return None

    def check_typed(self, value: Any) -> str | None:
        """:meth:`check` of a value of any type (from a YAML file): its type first, as ROS
        checks it (an integer is not a double)."""
        if self.is_array:
            if not isinstance(value, list):
                return f"{self.name}: expected a list of {LIST_WORDS[self.element]}, got {value!r}"
            if self.size is not None and len(value) != self.size:
                return f"{self.name}: expected {self.size} values, got {len(value)}"
            values = value
        else:
            values = [value]
        for v in values:
            problem = self._type_problem(v)
            if problem:
                return f"{self.name}: {problem}"
        return self.check(value)

    def _type_problem(self, v: Any) -> str | None:
        kind = self.element
        if kind == "bool" and not isinstance(v, bool):
            return f"expected true or false, got {v!r}"
        if kind == "string" and not isinstance(v, str):
            return f'expected a string (quote it: "{v}"), got {v!r}'
        if kind in ("int", "double") and (isinstance(v, bool) or not isinstance(v, (int, float))):
            return f"expected {KIND_WORDS[kind]}, got {v!r}"
        if kind == "int" and not isinstance(v, int):
            return f"expected an integer, got {v!r}"
        if kind == "double" and isinstance(v, int):
            return f"expected a double (write {v}.0: ROS refuses an integer here), got {v!r}"
        return None


@dataclasses.dataclass(frozen=True)
class ResolvedSchema:
    """A node's parameters for one robot, in declaration order, and its values' dataclass."""

    node: str
    source: str
    parameters: tuple[ParameterSpec, ...]
    values_type: type

    def __getitem__(self, name: str) -> ParameterSpec:
        for spec in self.parameters:
            if spec.name == name:
                return spec
        raise KeyError(name)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(spec.name for spec in self.parameters)

    def values(self, mapping: Mapping[str, Any]) -> Any:
        """The node's frozen values: ``mapping`` over the defaults (arrays as tuples)."""
        return self.values_type(**{s.name: _frozen(mapping.get(s.name, s.default)) for s in self.parameters})

    def defaults(self) -> Any:
        """The values when nothing is set."""
        return self.values({})

    def generate_parameter_library(self) -> dict:
        """This schema as generate_parameter_library reads it: includes expanded, robot
        quantities replaced by their values (an empty ``validation`` left out)."""
        out = {}
        for spec in self.parameters:
            entry: dict[str, Any] = {"type": spec.type, "default_value": spec.default}
            entry["description"] = spec.description
            if spec.read_only:
                entry["read_only"] = True
            validation: dict[str, Any] = {}
            if spec.size is not None:
                validation["fixed_size<>"] = [spec.size]
            if spec.low is not None:
                validation["element_bounds<>" if spec.is_array else "bounds<>"] = [spec.low, spec.high]
            if spec.choices is not None:
                validation["one_of<>"] = [list(spec.choices)]
            if spec.scheme:
                validation[SCHEME_VALIDATOR] = []
            if validation:
                entry["validation"] = validation
            out[spec.name] = entry
        return {self.node: out}


def _frozen(value: Any) -> Any:
    return tuple(value) if isinstance(value, (list, tuple)) else value


@dataclasses.dataclass(frozen=True)
class NodeSchema:
    """A node's schema as written, includes expanded, robot quantities still by name."""

    node: str
    source: str
    entries: tuple[tuple[str, Mapping[str, Any]], ...]

    def resolve(self, robot: Robot | None = None, defaults: Mapping[str, Any] | None = None) -> ResolvedSchema:
        """The schema for one robot.

        Args:
            robot: the robot quantities the schema names; None for a node that names none.
            defaults: defaults given by the node's code, for parameters whose schema has none.

        Returns:
            The resolved schema; a wrong entry is a :class:`SchemaError` naming the file and parameter.
        """
        specs = tuple(self._spec(name, entry, robot, defaults or {}) for name, entry in self.entries)
        camel = "".join(part.capitalize() for part in self.node.split("_"))
        values_type = dataclasses.make_dataclass(
            f"{camel}Parameters", [(s.name, s.python_type) for s in specs], frozen=True
        )
        values_type.__doc__ = f"The {self.node} node's parameters ({pathlib.Path(self.source).name})."
        return ResolvedSchema(self.node, self.source, specs, values_type)

    def resolve_one(self, name: str) -> ParameterSpec:
        """One parameter that names no robot quantity (``robot`` itself: it is read first, to
        load the robot the others are resolved for)."""
        entries = dict(self.entries)
        if name not in entries:
            raise SchemaError(f"{self.source}: {self.node} has no parameter {name!r}")
        return self._spec(name, entries[name], None, {})

    def _spec(self, name: str, entry: Mapping[str, Any], robot: Robot | None, defaults: Mapping[str, Any]):
        where = f"{self.source}: {self.node}.{name}"

        def quantity(value: Any) -> tuple[Any, str]:
            """A number, or a robot quantity's value; with its words for the docs."""
            if isinstance(value, str) and not isinstance(value, bool):
                if robot is None or value not in robot.quantities:
                    known = ", ".join(sorted(robot.quantities)) if robot else "none without a robot"
                    raise SchemaError(f"{where}: {value!r} is not a robot quantity ({known})")
                return robot.quantities[value], f"{value} = {robot.quantities[value]}"
            return value, _g(value)

        kind = entry.get("type")
        if kind not in TYPES:
            raise SchemaError(f"{where}: type {kind!r} is not one of {', '.join(TYPES)}")
        unknown = set(entry) - set(FIELDS)
        if unknown:
            raise SchemaError(f"{where}: unknown field {', '.join(sorted(unknown))} (fields: {', '.join(FIELDS)})")
        validation = entry.get("validation") or {}
        if not isinstance(validation, Mapping) or set(validation) - set(VALIDATORS):
            raise SchemaError(f"{where}: validation: expected a mapping of {', '.join(VALIDATORS)}")
        words: list[str] = []
        options: dict[str, Any] = {}
        for key, args in validation.items():
            args = [] if args is None else args
            if not isinstance(args, list):
                raise SchemaError(f"{where}: {key}: expected a list of arguments, got {args!r}")
            if key in ("bounds<>", "element_bounds<>"):
                if len(args) != 2:
                    raise SchemaError(f"{where}: {key}: expected [lower, upper]")
                (low, low_words), (high, high_words) = quantity(args[0]), quantity(args[1])
                options.update(low=low, high=high)
                words.append(f"{'each ' if key.startswith('element') else ''}in [{low_words}, {high_words}]")
            elif key == "fixed_size<>":
                if len(args) != 1:
                    raise SchemaError(f"{where}: {key}: expected [length]")
                options["size"], size_words = quantity(args[0])
                words.insert(0, f"{size_words} values")
            elif key == "one_of<>":
                if len(args) != 1 or not isinstance(args[0], list):
                    raise SchemaError(f"{where}: {key}: expected [[value, ...]]")
                options["choices"] = tuple(args[0])
                words.append(f"one of {', '.join(map(str, args[0]))}")
            else:
                options["scheme"] = True
                words.append("a mask or a Table 2 number")
        if robot is not None and name in robot.defaults:
            default = robot.defaults[name]
        elif "default_value" in entry:
            default = entry["default_value"]
            if isinstance(default, Mapping) and set(default) == {"fill", "size"}:
                default = [default["fill"]] * quantity(default["size"])[0]
            elif kind not in ("string", "string_array"):
                default = [quantity(v)[0] for v in default] if isinstance(default, list) else quantity(default)[0]
        elif name in defaults:
            default = list(defaults[name]) if isinstance(defaults[name], (list, tuple)) else defaults[name]
        else:
            raise SchemaError(f"{where}: no default_value (and the node gives none)")
        spec = ParameterSpec(
            name=name,
            type=kind,
            default=default,
            description=str(entry.get("description", "")),
            read_only=bool(entry.get("read_only", False)),
            check_scheme=robot.check_scheme if robot else None,
            constraints=entry.get("additional_constraints") or "; ".join(words),
            default_from_node="default_value" not in entry,
            **options,
        )
        problem = spec.check_typed(default)
        if problem:
            raise SchemaError(f"{where}: default_value: {problem}")
        return spec


def _read(path: pathlib.Path) -> Any:
    try:
        return yaml.safe_load(path.read_text())
    except OSError as error:
        raise SchemaError(f"{path}: cannot read: {error.strerror or error}") from None
    except yaml.YAMLError as error:
        raise SchemaError(f"{path}: not valid YAML: {' '.join(str(error).split())}") from None


def _root(data: Any, source: str) -> tuple[str, Mapping[str, Any]]:
    if not isinstance(data, Mapping) or len(data) != 1:
        raise SchemaError(f"{source}: expected one root key, the node's name, over its parameters")
    ((node, entries),) = data.items()
    if not isinstance(entries, Mapping):
        raise SchemaError(f"{source}: {node}: expected a mapping of parameters")
    return str(node), entries


def parse_schema(data: Any, source: str, shared: Mapping[str, Mapping[str, Any]] | None = None) -> NodeSchema:
    """A node schema from its parsed YAML, ``__include`` expanded from ``shared``.

    Args:
        data: the file's YAML.
        source: the file's name, for the messages.
        shared: the shared parameters by name (the shared schema's entries).

    Returns:
        The schema; a wrong entry is a :class:`SchemaError`.
    """
    node, raw = _root(data, source)
    entries: list[tuple[str, Mapping[str, Any]]] = []
    for name, entry in raw.items():
        if name != INCLUDE:
            if not isinstance(entry, Mapping):
                raise SchemaError(f"{source}: {node}.{name}: expected a mapping with a type")
            entries.append((str(name), entry))
            continue
        for item in entry if isinstance(entry, list) else [entry]:
            included, overrides = (item, {}) if isinstance(item, str) else next(iter(item.items()), (None, None))
            if shared is None or included not in shared or not isinstance(overrides, Mapping):
                raise SchemaError(f"{source}: {node}.{INCLUDE}: {item!r} is not a shared parameter")
            if "type" in overrides:
                raise SchemaError(f"{source}: {node}.{INCLUDE}: {included}: the type of a shared parameter is fixed")
            entries.append((included, {**shared[included], **overrides}))
    names = [name for name, _ in entries]
    twice = sorted({name for name in names if names.count(name) > 1})
    if twice:
        raise SchemaError(f"{source}: {node}: {', '.join(twice)} declared twice")
    return NodeSchema(node, source, tuple(entries))


def load_schema(path: str | pathlib.Path, shared_path: pathlib.Path = SHARED_SCHEMA) -> NodeSchema:
    """A schema file (:func:`parse_schema`), its includes from the shared schema file."""
    path = pathlib.Path(path)
    shared = None
    if path.resolve() != shared_path.resolve():
        _, shared = _root(_read(shared_path), str(shared_path))
    return parse_schema(_read(path), str(path), shared)


def node_schema_file(node_file: str | pathlib.Path) -> pathlib.Path:
    """The schema beside a node's module: ``nodes/controller.py`` -> ``nodes/controller.yaml``."""
    return pathlib.Path(node_file).with_suffix(".yaml")


def declared_names(schemas: Sequence[ResolvedSchema]) -> set[str]:
    """Every parameter name some schema declares."""
    return {name for schema in schemas for name in schema.names}
