"""ament_python package: console scripts go to lib/nao_coop_dynamics (setup.cfg).

It also builds the compiled kernel ``nao_coop_dynamics.native`` (src/*.cpp, pybind11)
against Pinocchio's C++ API and proxsuite's (the torque distribution), with nao_coop_kinematics'
C++ closure, which it extends
(nao_coop_kinematics.native_build: where Pinocchio and the closure are found).
"""

import pathlib

from setuptools import find_packages, setup

from nao_coop_kinematics.native_build import compile_in_parallel, kernel_extension

package_name = "nao_coop_dynamics"
here = pathlib.Path(__file__).resolve().parent
compile_in_parallel()
native = kernel_extension(
    f"{package_name}.native",
    sorted((here / "src").glob("*.cpp")),
    sorted((here / "src").glob("*.hpp")),
    with_proxsuite=True,
)


setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["nodes/*.yaml"]},  # the nodes' parameter schemas, beside them
    ext_modules=[native],
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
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
