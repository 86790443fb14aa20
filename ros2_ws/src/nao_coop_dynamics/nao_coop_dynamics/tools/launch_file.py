"""The part of ROS 2's launch XML that the suite's launch file uses, read without the launch
wheels (not on PyPI): ``<launch>`` with ``<arg>`` and ``<node>`` (``pkg``, ``exec``, ``name``,
``if``/``unless``, ``<param from=.../>`` and ``<param name=... value=.../>``), and the
substitutions ``$(var NAME)``, ``$(env NAME [DEFAULT])`` and ``$(find-pkg-share PKG)``.
Anything else is refused by name: a file that ``ros2 launch`` would read differently must not
start here. Pure: the environment and the package lookup are passed in.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ElementTree
from collections.abc import Callable, Mapping
from dataclasses import dataclass

SUBSTITUTION = re.compile(r"\$\(([^()]*)\)")
TRUE, FALSE = ("true", "1"), ("false", "0")  # as launch's boolean conditions


class LaunchFileError(ValueError):
    """A launch file, or an argument for it, that cannot be used: one line naming what."""


@dataclass(frozen=True)
class LaunchArg:
    """A declared argument: its name, its default (None: required) and what it is."""

    name: str
    default: str | None
    description: str


@dataclass(frozen=True)
class NodeAction:
    """A node to start: ``lib/<package>/<executable>`` with these ROS arguments."""

    package: str
    executable: str
    name: str | None
    params_files: tuple[str, ...]
    params: tuple[tuple[str, str], ...]

    def ros_args(self) -> list[str]:
        """The command line after the executable, as ``ros2 launch`` would give it."""
        args = ["--ros-args"]
        if self.name:
            args += ["-r", f"__node:={self.name}"]
        for path in self.params_files:
            args += ["--params-file", path]
        for key, value in self.params:
            args += ["-p", f"{key}:={value}"]
        return args


@dataclass(frozen=True)
class LaunchPlan:
    """A launch file read: its arguments (with the values used) and its nodes, in order."""

    args: tuple[LaunchArg, ...]
    values: Mapping[str, str]
    nodes: tuple[NodeAction, ...]


def parse_overrides(texts: list[str]) -> dict[str, str]:
    """``NAME:=VALUE`` texts (as ``ros2 launch`` takes them) to a dict."""
    overrides = {}
    for text in texts:
        name, sep, value = text.partition(":=")
        if not sep or not name:
            raise LaunchFileError(f"launch argument {text!r}: expected NAME:=VALUE")
        overrides[name] = value
    return overrides


def read_launch(
    text: str,
    overrides: Mapping[str, str],
    environ: Mapping[str, str],
    package_share: Callable[[str], str],
    source: str = "launch file",
) -> LaunchPlan:
    """Read a launch file.

    Args:
        text: the XML.
        overrides: argument values given on the command line (``NAME:=VALUE``).
        environ: the environment, for ``$(env ...)``.
        package_share: a package's share directory, for ``$(find-pkg-share ...)``.
        source: the file's name, in messages.

    Returns:
        The arguments and the nodes to start (those whose ``if``/``unless`` holds).
    """
    try:
        root = ElementTree.fromstring(text)
    except ElementTree.ParseError as error:
        raise LaunchFileError(f"{source}: not XML ({error})") from None
    if root.tag != "launch":
        raise LaunchFileError(f"{source}: the root element is <{root.tag}>, not <launch>")
    values: dict[str, str] = {}
    args: list[LaunchArg] = []
    nodes: list[NodeAction] = []

    def substitute(value: str, where: str) -> str:
        def one(match: re.Match) -> str:
            kind, *words = match.group(1).split()
            if kind == "var" and len(words) == 1:
                if words[0] not in values:
                    raise LaunchFileError(f"{source}: {where}: $(var {words[0]}) is not a declared argument")
                return values[words[0]]
            if kind == "env" and len(words) in (1, 2):
                if words[0] in environ:
                    return environ[words[0]]
                if len(words) == 2:
                    return words[1]
                raise LaunchFileError(f"{source}: {where}: environment variable {words[0]} is not set")
            if kind == "find-pkg-share" and len(words) == 1:
                return package_share(words[0])
            raise LaunchFileError(f"{source}: {where}: substitution $({match.group(1)}) is not supported here")

        return SUBSTITUTION.sub(one, value)

    def condition(element: ElementTree.Element, where: str) -> bool:
        for attribute, wanted in (("if", True), ("unless", False)):
            if attribute in element.attrib:
                value = substitute(element.attrib[attribute], where).strip().lower()
                if value not in TRUE + FALSE:
                    raise LaunchFileError(f"{source}: {where}: {attribute}={value!r} is not true or false")
                if (value in TRUE) != wanted:
                    return False
        return True

    declared = {a.attrib.get("name") for a in root if a.tag == "arg"}
    unknown = sorted(set(overrides) - declared)
    if unknown:
        raise LaunchFileError(
            f"launch argument {unknown[0]!r} is not declared by {source} (it takes: {', '.join(sorted(declared))})"
        )
    for element in root:
        if element.tag == "arg":
            name = element.attrib.get("name")
            if not name:
                raise LaunchFileError(f"{source}: an <arg> without a name")
            default = element.attrib.get("default")
            args.append(LaunchArg(name, default, element.attrib.get("description", "")))
            if name in overrides:
                values[name] = overrides[name]
            elif default is not None:
                values[name] = substitute(default, f"argument {name}")
            else:
                raise LaunchFileError(f"{source}: argument {name} is required: give {name}:=VALUE")
        elif element.tag == "node":
            nodes.extend(_node(element, substitute, condition, source))
        else:
            raise LaunchFileError(f"{source}: <{element.tag}> is not supported here (only <arg> and <node>)")
    return LaunchPlan(tuple(args), values, tuple(nodes))


def _node(element, substitute, condition, source: str) -> list[NodeAction]:
    package, executable = element.attrib.get("pkg"), element.attrib.get("exec")
    if not package or not executable:
        raise LaunchFileError(f"{source}: a <node> needs pkg and exec")
    where = f"node {package}/{executable}"
    extra = sorted(set(element.attrib) - {"pkg", "exec", "name", "if", "unless", "output"})
    if extra:
        raise LaunchFileError(f"{source}: {where}: attribute {extra[0]!r} is not supported here")
    if not condition(element, where):
        return []
    files, params = [], []
    for child in element:
        if child.tag != "param":
            raise LaunchFileError(f"{source}: {where}: <{child.tag}> is not supported here (only <param>)")
        if "from" in child.attrib:
            files.append(substitute(child.attrib["from"], where))
        elif "name" in child.attrib and "value" in child.attrib:
            params.append((child.attrib["name"], substitute(child.attrib["value"], where)))
        else:
            raise LaunchFileError(f"{source}: {where}: a <param> needs from=, or name= and value=")
    name = element.attrib.get("name")
    return [NodeAction(package, executable, substitute(name, where) if name else None, tuple(files), tuple(params))]
