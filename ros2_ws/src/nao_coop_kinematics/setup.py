"""ament_python package: console scripts go to lib/nao_coop_kinematics (setup.cfg), so
that ``ros2 run nao_coop_kinematics <name>`` finds them; the config files are installed
to share/nao_coop_kinematics/config, where the loader looks for them.

Its compiled closure is the colcon package nao_coop_native's module (``nao_coop_native``):
nothing is compiled here."""

import glob
import os

from setuptools import find_packages, setup

package_name = "nao_coop_kinematics"
here = os.path.dirname(os.path.abspath(__file__))
config_files = sorted(f for f in glob.glob(os.path.join(here, "..", "..", "..", "config", "*")) if os.path.isfile(f))
# the motors' thermal data (issue 27), a file per robot until the robot description holds them
thermal_files = sorted(glob.glob(os.path.join(here, "..", "..", "..", "config", "thermal", "*.yaml")))
robot_files = sorted(glob.glob(os.path.join(here, "..", "..", "..", "config", "robots", "*.yaml")))

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["nodes/*.yaml"]},  # the nodes' parameter schemas, beside them
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", [os.path.relpath(f, here) for f in config_files]),
        ("share/" + package_name + "/config/thermal", [os.path.relpath(f, here) for f in thermal_files]),
        ("share/" + package_name + "/config/robots", [os.path.relpath(f, here) for f in robot_files]),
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
