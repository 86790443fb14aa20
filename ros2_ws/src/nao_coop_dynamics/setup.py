"""ament_python package: console scripts go to lib/nao_coop_dynamics (setup.cfg).

It also builds the compiled kernel ``nao_coop_dynamics.native`` (src/*.cpp, pybind11)
against Pinocchio's C++ API. Pinocchio, Eigen and Boost are looked up, first prefix
holding them wins, in: $NAO_COOP_PINOCCHIO_PREFIX, the ``cmeel.prefix`` of each
site-packages on sys.path (the ``pin`` and ``cmeel-eigen`` wheels), then every prefix
of $CMAKE_PREFIX_PATH and $AMENT_PREFIX_PATH (a ROS install), then /usr/local and /usr.
setuptools rebuilds the extension only when a source or header is newer than it.
"""

import os
import pathlib
import sys

from setuptools import Extension, find_packages, setup

package_name = "nao_coop_dynamics"
here = pathlib.Path(__file__).resolve().parent


def _prefixes() -> list[pathlib.Path]:
    candidates = [os.environ.get("NAO_COOP_PINOCCHIO_PREFIX", "")]
    # sys.path, not sysconfig: colcon's sitecustomize points sys.prefix at the install space
    candidates += [str(pathlib.Path(entry) / "cmeel.prefix") for entry in sys.path if entry]
    for variable in ("CMAKE_PREFIX_PATH", "AMENT_PREFIX_PATH"):
        candidates += os.environ.get(variable, "").split(os.pathsep)
    candidates += ["/usr/local", "/usr"]
    seen, out = set(), []
    for candidate in candidates:
        if candidate and candidate not in seen and pathlib.Path(candidate).is_dir():
            seen.add(candidate)
            out.append(pathlib.Path(candidate))
    return out


def _find(marker: str, what: str) -> pathlib.Path:
    for prefix in _prefixes():
        if (prefix / marker).exists():
            return prefix
    raise SystemExit(
        f"setup.py: {what} not found (looked for {marker} under "
        f"{', '.join(map(str, _prefixes()))}); install the pin and cmeel-eigen wheels "
        "(requirements.txt) or set NAO_COOP_PINOCCHIO_PREFIX"
    )


def _library_dir(prefix: pathlib.Path, name: str) -> pathlib.Path:
    for sub in ("lib", "lib64", "lib/x86_64-linux-gnu", "lib/aarch64-linux-gnu"):
        if list((prefix / sub).glob(f"lib{name}.so*")):
            return prefix / sub
    raise SystemExit(f"setup.py: lib{name}.so not found under {prefix}")


def _kernel_extension() -> Extension:
    import pybind11

    pinocchio = _find("include/pinocchio/multibody.hpp", "Pinocchio's C++ headers")
    eigen = _find("include/eigen3/Eigen/Core", "Eigen")
    boost = _find("include/boost/serialization/serialization.hpp", "Boost.Serialization")
    library_dirs = sorted(
        {str(_library_dir(pinocchio, "pinocchio_default")), str(_library_dir(boost, "boost_serialization"))}
    )
    sources = sorted(str(p) for p in (here / "src").glob("*.cpp"))
    return Extension(
        f"{package_name}.native",
        sources=sources,
        depends=sorted(str(p) for p in (here / "src").glob("*.hpp")),
        include_dirs=[
            pybind11.get_include(),
            str(pinocchio / "include"),
            str(eigen / "include" / "eigen3"),
            str(boost / "include"),
        ],
        library_dirs=library_dirs,
        runtime_library_dirs=library_dirs,
        libraries=["pinocchio_default", "boost_serialization"],
        define_macros=[
            ("PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION", None),
            ("BOOST_MPL_LIMIT_LIST_SIZE", "30"),
            ("BOOST_MPL_LIMIT_VECTOR_SIZE", "30"),
            ("BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", None),
            ("BOOST_FUSION_INVOKE_MAX_ARITY", "12"),
            ("NDEBUG", None),
        ],
        # portable code (no -march=native): the build may run on another machine than the study
        extra_compile_args=["-std=c++17", "-O2", "-g0", "-fvisibility=hidden", "-Wno-deprecated-declarations"],
        language="c++",
    )


setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    ext_modules=[_kernel_extension()],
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
            "recorder = nao_coop_dynamics.nodes.recorder:main",
            "replay = nao_coop_dynamics.nodes.replay:main",
        ]
    },
)
