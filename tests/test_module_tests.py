"""Every module with logic has a test file of its own, at the path its name gives.

The convention (:func:`test_file_of`): the test of ``nao_coop_kinematics/<room>/<m>.py`` is
``tests/kinematics/test_<m>.py`` and of ``nao_coop_dynamics/...`` ``tests/dynamics/test_<m>.py``;
of a ROS-side module (``ros/``, ``nodes/``, ``tools/``) ``tests/ros/test_<m>.py``; of a bag module
``tests/dynamics/test_bag_<m>.py``; of a command line module ``tests/<package>/test_cli_<m>.py``.
A module "without logic" (no function or method: a docstring, imports, constants, enums, plain
records) needs none. The rest are listed below, each with its reason.
"""

from __future__ import annotations

import ast
import pathlib

import pytest

REPO = pathlib.Path(__file__).resolve().parents[1]
SRC = REPO / "ros2_ws" / "src"
TESTS = REPO / "tests"
PACKAGES = {"nao_coop_kinematics": "kinematics", "nao_coop_dynamics": "dynamics"}
ROS_ROOMS = {"ros", "nodes", "tools"}

# Tests named otherwise than the convention, kept where they are.
NAMED_OTHERWISE = {
    "nao_coop_kinematics.cli.main": "tests/kinematics/test_cli.py",
    "nao_coop_kinematics.nodes.scene": "tests/ros/test_scene_node.py",
}

# module -> why it has no test file of its own.
WITHOUT_OWN_TEST = {
    # the nodes are adapters over their cores (each core has its own test file); each node is tested running
    "nao_coop_kinematics.nodes.kinematics": "runs in every suite test (tests/ros/test_suite.py, test_set_scheme.py)",
    "nao_coop_dynamics.nodes.control_loop": "the composed layout: tests/ros/test_in_process.py, test_demo.py",
    "nao_coop_dynamics.nodes.controller": "runs in every suite test (tests/ros/test_suite.py, test_fault_switch.py)",
    "nao_coop_dynamics.nodes.scheme_manager": "tests/ros/test_suite.py, test_described_scheme_manager.py",
    "nao_coop_dynamics.nodes.sim_driver": "tests/ros/test_suite.py, test_mujoco_driver.py, test_fault_switch.py",
    "nao_coop_dynamics.nodes.recorder": "tests/ros/test_bags.py (recording, a kill -9 and its repair)",
    "nao_coop_dynamics.nodes.replay": "tests/ros/test_bags.py (a bag played back)",
    "nao_coop_dynamics.cli.suite_params": "tests/dynamics/test_suite_params.py (the schemas and a params file)",
}


def modules() -> dict[str, pathlib.Path]:
    """Every module of the two Python packages (``__init__`` files included), by dotted name."""
    out = {}
    for package in PACKAGES:
        root = SRC / package / package
        for path in sorted(root.rglob("*.py")):
            parts = path.relative_to(root).with_suffix("").parts
            out[".".join((package, *parts)).removesuffix(".__init__")] = path
    return out


def has_logic(source: str) -> bool:
    """True if the module defines a function or a method (anything else is declarations)."""
    return any(
        isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda) for node in ast.walk(ast.parse(source))
    )


def test_file_of(name: str) -> str:
    """The test file of a module by the convention, relative to the repository."""
    if name in NAMED_OTHERWISE:
        return NAMED_OTHERWISE[name]
    package, *rest = name.split(".")
    room, stem = (rest[0] if len(rest) > 1 else ""), rest[-1]
    if room == "cli":
        return f"tests/{PACKAGES[package]}/test_cli_{stem}.py"
    if room == "bags":
        return f"tests/dynamics/test_bag_{stem}.py"
    if room in ROS_ROOMS:
        return f"tests/ros/test_{stem}.py"
    return f"tests/{PACKAGES[package]}/test_{stem}.py"


test_file_of.__test__ = False  # not a test: pytest collects test_* functions

MODULES = modules()
WITH_LOGIC = sorted(name for name, path in MODULES.items() if has_logic(path.read_text()))


def test_every_module_with_logic_has_its_test_file():
    missing = [
        f"{name}: no {test_file_of(name)}"
        for name in WITH_LOGIC
        if name not in WITHOUT_OWN_TEST and not (REPO / test_file_of(name)).is_file()
    ]
    assert not missing, "modules without a test file of their own:\n" + "\n".join(missing)


def test_no_two_modules_share_a_test_file():
    files: dict[str, list[str]] = {}
    for name in WITH_LOGIC:
        files.setdefault(test_file_of(name), []).append(name)
    assert not {f: n for f, n in files.items() if len(n) > 1}


@pytest.mark.parametrize("name", sorted(WITHOUT_OWN_TEST))
def test_each_exemption_is_still_needed(name):
    """An exempt module exists, has logic and has no test file yet: else its entry goes."""
    assert name in MODULES, f"{name} is exempt but no longer exists: remove it from WITHOUT_OWN_TEST"
    assert name in WITH_LOGIC, f"{name} is exempt but has no logic: remove it from WITHOUT_OWN_TEST"
    assert not (REPO / test_file_of(name)).is_file(), f"{name} has {test_file_of(name)} now: remove its exemption"


@pytest.mark.parametrize("name", sorted(NAMED_OTHERWISE))
def test_each_other_name_points_at_a_test(name):
    assert name in MODULES and (REPO / NAMED_OTHERWISE[name]).is_file(), name


def test_the_rule_sees_logic_and_declarations():
    assert has_logic("def f():\n    return 1\n")
    assert has_logic("class A:\n    def m(self):\n        pass\n")
    assert not has_logic('"""doc"""\nfrom x import y\n__all__ = ["y"]\nN = 3\n')
    assert not has_logic("import enum\nclass S(enum.StrEnum):\n    OK = 'ok'\n")


def test_the_convention_names_the_expected_files():
    assert test_file_of("nao_coop_kinematics.closure.closure") == "tests/kinematics/test_closure.py"
    assert test_file_of("nao_coop_dynamics.sim.mujoco.mujoco_plant") == "tests/dynamics/test_mujoco_plant.py"
    assert test_file_of("nao_coop_dynamics.kernel") == "tests/dynamics/test_kernel.py"
    assert test_file_of("nao_coop_kinematics.ros.health") == "tests/ros/test_health.py"
    assert test_file_of("nao_coop_dynamics.bags.reader") == "tests/dynamics/test_bag_reader.py"
    assert test_file_of("nao_coop_kinematics.cli.solve") == "tests/kinematics/test_cli_solve.py"
    assert {"nao_coop_kinematics.closure.closure", "nao_coop_dynamics.model.clidm"} <= set(WITH_LOGIC)
