"""The import rule of README.md ("Architecture"), checked on the sources (AST, no import):

- a core module (a package's top level) imports neither rclpy, nor any ``*_msgs`` package,
  nor a ROS side (``nao_coop_kinematics.ros``, ``nao_coop_dynamics.nodes``/``bags``/``tools``),
  nor an application layer (``cli``);
- the kinematics package imports nothing of the dynamics package;
- the dynamics core imports only the kinematics core;
- no module imports a private name (``_x``) from another module.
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
ROS_SIDES = {"nao_coop_kinematics.ros", "nao_coop_dynamics.nodes", "nao_coop_dynamics.bags", "nao_coop_dynamics.tools"}
APPS = {"nao_coop_kinematics.cli", "nao_coop_dynamics.cli"}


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
        "nao_coop_kinematics.closure",
        "nao_coop_kinematics.ros.kinematics_node",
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


def test_the_rule_catches_a_violation(tmp_path):
    """The checks above can fail: a core module importing rclpy and a private name is caught."""
    bad = tmp_path / "bad.py"
    bad.write_text("import rclpy\nfrom nao_coop_kinematics.cli.main import _cmd_summary\n")
    found = imports("nao_coop_dynamics.bad", bad)
    assert ("rclpy", []) in found
    assert any(names == ["_cmd_summary"] for _, names in found)
    assert within("nao_coop_kinematics.cli.main", APPS)
