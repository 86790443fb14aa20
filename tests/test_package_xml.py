"""Every package.xml declares what its Python code imports: the message packages, rclpy and
the Python libraries (under their rosdep keys), so that rosdep installs them on a full ROS
machine."""

from __future__ import annotations

import ast
import pathlib
import sys
import xml.etree.ElementTree as ElementTree

import pytest

SRC = pathlib.Path(__file__).resolve().parents[1] / "ros2_ws" / "src"
# top-level import -> rosdep key
ROSDEP = {
    "numpy": "python3-numpy",
    "yaml": "python3-yaml",
    "pinocchio": "pinocchio",
    "scipy": "python3-scipy",
    "matplotlib": "python3-matplotlib",
    "mcap": "python3-mcap",
    "mcap_ros2": "python3-mcap-ros2-support",
    "mujoco": "python3-mujoco",
    "PIL": "python3-pil",
    "dask": "python3-dask",
    "distributed": "python3-distributed",
    "tqdm": "python3-tqdm",
    "rich": "python3-rich",
    "proxsuite": "proxsuite",
    "imageio": "python3-imageio",
    "imageio_ffmpeg": "python3-imageio-ffmpeg",
    "rosbags": "python3-rosbags",
    "hypothesis": None,
    "pytest": None,
    "playwright": "python3-playwright",
    "selenium": "python3-selenium",
    "ament_index_python": "ament_index_python",
    "xacro": "xacro",
}
# imported only by the build (setup.py): declared as <build_depend>
BUILD = {"setuptools": "python3-setuptools"}
ROS = {"rclpy", "builtin_interfaces", "rcl_interfaces", "rosgraph_msgs", "std_srvs"}


def third_party_imports(package: str) -> set[str]:
    found = set()
    for path in (SRC / package / package).rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = (
                [a.name for a in node.names]
                if isinstance(node, ast.Import)
                else [node.module]
                if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module
                else []
            )
            found |= {n.split(".")[0] for n in names}
    return {n for n in found if n not in sys.stdlib_module_names and n != package and n != "__future__"}


def declared(package: str, tags: tuple[str, ...] = ("depend", "exec_depend")) -> set[str]:
    root = ElementTree.parse(SRC / package / "package.xml").getroot()
    return {e.text.strip() for e in root if e.tag in tags and e.text}


@pytest.mark.parametrize("package", ["nao_coop_kinematics", "nao_coop_dynamics"])
def test_every_import_is_a_declared_dependency(package):
    missing = []
    for name in sorted(third_party_imports(package)):
        if name in BUILD:
            if BUILD[name] not in declared(package, ("depend", "build_depend")):
                missing.append(f"{name} -> <build_depend>{BUILD[name]}</build_depend>")
            continue
        if name.startswith("nao_coop_") or name.endswith("_msgs") or name in ROS:
            key = name
        elif name in ROSDEP:
            key = ROSDEP[name]
            if key is None:
                continue
        else:
            missing.append(f"{name} (no rosdep key known: add it to ROSDEP)")
            continue
        if key not in declared(package):
            missing.append(f"{name} -> <exec_depend>{key}</exec_depend>")
    assert not missing, f"{package}/package.xml lacks: {missing}"


def test_the_compiled_kernel_declares_its_build_dependencies():
    """nao_coop_native compiles one pybind11 module against Pinocchio, Eigen and proxsuite (CMake):
    rosdep must know; both Python packages run on it."""
    needed = {"pybind11-dev", "pinocchio", "eigen", "proxsuite"}
    native = declared("nao_coop_native", ("depend", "build_depend"))
    assert needed <= native, needed - native
    assert {"ament_cmake", "ament_cmake_python"} <= declared("nao_coop_native", ("buildtool_depend",))
    for package in ("nao_coop_kinematics", "nao_coop_dynamics"):
        assert "nao_coop_native" in declared(package), package
