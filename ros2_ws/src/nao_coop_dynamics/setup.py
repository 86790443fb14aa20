"""ament_python package: console scripts go to lib/nao_coop_dynamics (setup.cfg).

Its compiled kernel is the colcon package nao_coop_native's module (``nao_coop_native``):
nothing is compiled here.
"""

from setuptools import find_packages, setup

package_name = "nao_coop_dynamics"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["nodes/*.yaml"]},  # the nodes' parameter schemas, beside them
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/launch", ["launch/suite.launch.xml"]),  # ros2 launch, and nao-coop up
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="nao-coop maintainers",
    maintainer_email="maintainers@nao-coop.example.org",
    description="Closed-loop dynamics of NAO's two cooperating arms.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "nao-coop = nao_coop_dynamics.cli.main:main",
            "controller = nao_coop_dynamics.nodes.controller:main",
            "scheme_manager = nao_coop_dynamics.nodes.scheme_manager:main",
            "sim_driver = nao_coop_dynamics.nodes.sim_driver:main",
            "control_loop = nao_coop_dynamics.nodes.control_loop:main",
            "recorder = nao_coop_dynamics.nodes.recorder:main",
            "replay = nao_coop_dynamics.nodes.replay:main",
        ]
    },
)
