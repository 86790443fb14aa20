"""ament_python package: console scripts go to lib/nao_coop_kinematics (setup.cfg), so
that ``ros2 run nao_coop_kinematics <name>`` finds them; the config files are installed
to share/nao_coop_kinematics/config, where the loader looks for them.

It also builds the compiled closure ``nao_coop_kinematics.native`` (src/, pybind11,
against Pinocchio's C++ API: nao_coop_kinematics/native_build.py) and installs its C++ to
share/nao_coop_kinematics/src, from where nao_coop_dynamics compiles it into its kernel."""

import glob
import os
import pathlib
import sys

from setuptools import find_packages, setup

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from nao_coop_kinematics.native_build import compile_in_parallel, kernel_extension  # noqa: E402

package_name = "nao_coop_kinematics"
here = os.path.dirname(os.path.abspath(__file__))
config_files = sorted(f for f in glob.glob(os.path.join(here, "..", "..", "..", "config", "*")) if os.path.isfile(f))
# the motors' thermal data (issue 27), a file per robot until the robot description holds them
thermal_files = sorted(glob.glob(os.path.join(here, "..", "..", "..", "config", "thermal", "*.yaml")))
cpp = pathlib.Path(here) / "src"
# the closure's C++ without this package's binding, for nao_coop_dynamics' kernel
closure_files = sorted(
    str(p.relative_to(here)) for p in cpp.iterdir() if p.suffix in (".hpp", ".cpp") and p.name != "native.cpp"
)
compile_in_parallel()
native = kernel_extension(f"{package_name}.native", [cpp / "native.cpp"], sorted(cpp.glob("*.hpp")))

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["nodes/*.yaml"]},  # the nodes' parameter schemas, beside them
    ext_modules=[native],
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", [os.path.relpath(f, here) for f in config_files]),
        ("share/" + package_name + "/config/thermal", [os.path.relpath(f, here) for f in thermal_files]),
        ("share/" + package_name + "/src", closure_files),
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="nao-coop maintainers",
    maintainer_email="maintainers@nao-coop.example.org",
    description="Model and closed-chain kinematics of NAO's two cooperating arms.",
    license="Apache-2.0",
    # the nao-coop console script is installed by nao_coop_dynamics (it adds the dynamics
    # commands); `python -m nao_coop_kinematics.cli.main` runs the kinematics commands alone
    entry_points={
        "console_scripts": [
            "kinematics = nao_coop_kinematics.nodes.kinematics:main",
            "scene = nao_coop_kinematics.nodes.scene:main",
        ]
    },
)
