"""The import rule of README.md ("Architecture"), checked on the sources (AST, no import):

- a core module (a package's top level) imports neither rclpy, nor any ``*_msgs`` package,
  nor a ROS side (``nao_coop_kinematics.ros``, ``nao_coop_dynamics.nodes``/``bags``/``tools``),
  nor an application layer (``cli``);
- the kinematics package imports nothing of the dynamics package;
- the dynamics core imports only the kinematics core;
- no module imports a private name (``_x``) from another module;
- each room (a subpackage, or a module at a package's top level) imports only the rooms below
  it, as :data:`ROOMS` lists them: the mathematics never reaches up into the study, the plants
  or a report.
"""

from __future__ import annotations

import ast
import pathlib

import pytest

SRC = pathlib.Path(__file__).resolve().parents[1] / "ros2_ws" / "src"
PACKAGES = {
    "nao_coop_kinematics": SRC / "nao_coop_kinematics" / "nao_coop_kinematics",
    "nao_coop_dynamics": SRC / "nao_coop_dynamics" / "nao_coop_dynamics",
}
ROS_SIDES = {
    "nao_coop_kinematics.ros",
    "nao_coop_kinematics.nodes",
    "nao_coop_dynamics.ros",
    "nao_coop_dynamics.nodes",
    "nao_coop_dynamics.bags",
    "nao_coop_dynamics.tools",
}
APPS = {"nao_coop_kinematics.cli", "nao_coop_dynamics.cli"}


KIN_CORE = {"model", "schemes", "actuation", "closure", "analysis", "planning", "runtime", "viz"}
# room -> the rooms of its own package it may import (a room always imports itself). The other
# package's rooms: the dynamics package may import every kinematics room but cli and nodes.
ROOMS = {
    "nao_coop_kinematics": {
        "model": set(),
        "schemes": {"model"},
        "actuation": {"model", "schemes"},
        "closure": {"model", "schemes", "actuation"},
        "analysis": {"model", "schemes", "actuation", "closure"},
        "planning": {"model", "schemes", "actuation", "closure", "analysis"},
        # the nodes' pure pieces (protocols, time passed in), above the cores they drive
        "runtime": {"model", "schemes", "actuation", "closure", "analysis", "planning"},
        "viz": {"model", "schemes", "actuation", "closure"},
        "ros": KIN_CORE,
        "cli": KIN_CORE,
        "nodes": KIN_CORE | {"ros"},
    },
    "nao_coop_dynamics": {
        "distribution": set(),
        "model": {"distribution"},
        "kernel": {"model"},
        "control": {"model", "distribution", "kernel"},
        "sim": {"model", "control", "kernel"},
        "study": {"model", "distribution", "kernel", "control"},
        "report": {"model", "study"},
        # the nodes' protocols (state machines, time passed in), apart from the laws they run
        # so that a node is an adapter and a compiled twin can pass the same tables
        "runtime": {"model", "control"},
        # messages to and from the runtime cores (and the controller's CDR writers)
        "ros": {"runtime"},
        "bags": {"model", "control", "report"},
        "tools": set(),
        "cli": {"model", "study", "report", "bags", "tools", "sim"},
        "nodes": {"model", "distribution", "kernel", "control", "sim", "runtime", "ros", "bags"},
    },
}
KINEMATICS_ROOMS_FOR_DYNAMICS = {
    "ros": KIN_CORE | {"ros"},
    "nodes": KIN_CORE | {"ros"},
    "bags": KIN_CORE | {"ros"},
    "tools": KIN_CORE | {"ros", "cli"},
    "cli": KIN_CORE | {"cli"},
}


def room_of(module: str) -> tuple[str, str]:
    """(package, room) of a dotted module name: its first subpackage, or its top-level module."""
    parts = module.split(".")
    return parts[0], (parts[1] if len(parts) > 1 else "")


def modules() -> list[tuple[str, pathlib.Path]]:
    out = []
    for package, root in PACKAGES.items():
        for path in sorted(root.rglob("*.py")):
            parts = path.relative_to(root).with_suffix("").parts
            name = ".".join((package, *parts))
            out.append((name.removesuffix(".__init__"), path))
    return out


def imports(name: str, path: pathlib.Path) -> list[tuple[str, list[str]]]:
    """(imported module, names taken from it) of every import in the file, relative ones resolved."""
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found += [(alias.name, []) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            found.append((module, [alias.name for alias in node.names]))
    return found


def is_core(name: str) -> bool:
    return not any(name == side or name.startswith(side + ".") for side in ROS_SIDES | APPS)


def within(module: str, prefixes: set[str]) -> bool:
    return any(module == p or module.startswith(p + ".") for p in prefixes)


MODULES = modules()


def test_the_layout_is_found():
    names = {name for name, _ in MODULES}
    assert {
        "nao_coop_kinematics.closure.closure",
        "nao_coop_kinematics.nodes.kinematics",
        "nao_coop_dynamics.nodes.controller",
        "nao_coop_dynamics.bags.reader",
    } <= names


@pytest.mark.parametrize("name, path", [(n, p) for n, p in MODULES if is_core(n)], ids=lambda x: str(x))
def test_core_modules_import_no_ros(name, path):
    for module, _ in imports(name, path):
        assert module.split(".")[0] != "rclpy" and not module.split(".")[0].endswith("_msgs"), (name, module)
        assert not within(module, ROS_SIDES | APPS), (name, module)
        if name.startswith("nao_coop_dynamics"):
            assert not module.startswith("nao_coop_kinematics") or is_core(module), (name, module)


@pytest.mark.parametrize(
    "name, path", [(n, p) for n, p in MODULES if n.startswith("nao_coop_kinematics")], ids=lambda x: str(x)
)
def test_kinematics_imports_nothing_of_dynamics(name, path):
    assert not any(module.startswith("nao_coop_dynamics") for module, _ in imports(name, path))


@pytest.mark.parametrize("name, path", MODULES, ids=lambda x: str(x))
def test_no_private_name_is_imported(name, path):
    for module, names in imports(name, path):
        if module == "__future__":
            continue
        private = [n for n in names if n.startswith("_")] + [
            p for p in module.split(".") if p.startswith("_") and p != "__init__"
        ]
        assert not private, (name, module, private)


@pytest.mark.parametrize("name, path", MODULES, ids=lambda x: str(x))
def test_rooms_import_only_the_rooms_below(name, path):
    package, room = room_of(name)
    if not room:
        return
    assert room in ROOMS[package], f"{name}: room {room!r} is not in test_layering.ROOMS"
    for module, _ in imports(name, path):
        other, target = room_of(module)
        if other not in ROOMS or not target or target == room and other == package:
            continue
        if other == package:
            allowed = ROOMS[package][room]
        else:  # the dynamics package importing a kinematics room
            allowed = KINEMATICS_ROOMS_FOR_DYNAMICS.get(room, KIN_CORE)
        assert target in allowed, f"{name} imports {module}: {other}.{room} may not import {other}.{target}"


def test_every_room_is_listed():
    """ROOMS names exactly the rooms on disk: a new subpackage is placed in it on purpose."""
    for package, root in PACKAGES.items():
        on_disk = {p.name for p in root.iterdir() if p.is_dir() and (p / "__init__.py").is_file()}
        on_disk |= {p.stem for p in root.glob("*.py") if p.stem != "__init__"}
        assert on_disk == set(ROOMS[package]), (package, sorted(on_disk ^ set(ROOMS[package])))


def test_the_rule_catches_a_violation(tmp_path):
    """The checks above can fail: a core module importing rclpy and a private name is caught."""
    bad = tmp_path / "bad.py"
    bad.write_text("import rclpy\nfrom nao_coop_kinematics.cli.main import _cmd_summary\n")
    found = imports("nao_coop_dynamics.bad", bad)
    assert ("rclpy", []) in found
    assert any(names == ["_cmd_summary"] for _, names in found)
    assert within("nao_coop_kinematics.cli.main", APPS)
