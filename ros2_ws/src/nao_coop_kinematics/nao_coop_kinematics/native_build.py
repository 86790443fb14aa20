"""Build support for the compiled kernels: the setuptools Extension of a pybind11 module
built against Pinocchio's C++ API (no rclpy, no Pinocchio import: setup.py runs it).

Used by this package's setup.py (``nao_coop_kinematics.native``, the closure) and by
nao_coop_dynamics' (``nao_coop_dynamics.native``, which compiles this package's C++
closure too, from :func:`closure_source_dir`). Pinocchio, Eigen and Boost are looked up,
first prefix holding them wins, in: $NAO_COOP_PINOCCHIO_PREFIX, the ``cmeel.prefix`` of
each site-packages on sys.path (the ``pin`` and ``cmeel-eigen`` wheels), then every prefix
of $CMAKE_PREFIX_PATH and $AMENT_PREFIX_PATH (a ROS install), then /usr/local and /usr.
setuptools rebuilds an extension only when a source or header is newer than it.
"""

from __future__ import annotations

import os
import pathlib
import sys

from setuptools import Extension

CLOSURE_HEADER = "closure.hpp"


def prefixes() -> list[pathlib.Path]:
    """The install prefixes searched for Pinocchio, Eigen and Boost, in order."""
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


def find_prefix(marker: str, what: str) -> pathlib.Path:
    """The first prefix holding ``marker``; SystemExit naming what is missing otherwise."""
    for prefix in prefixes():
        if (prefix / marker).exists():
            return prefix
    raise SystemExit(
        f"setup.py: {what} not found (looked for {marker} under "
        f"{', '.join(map(str, prefixes()))}); install the pin and cmeel-eigen wheels "
        "(requirements.txt) or set NAO_COOP_PINOCCHIO_PREFIX"
    )


def library_dir(prefix: pathlib.Path, name: str) -> pathlib.Path:
    """The folder of ``lib<name>.so`` under ``prefix``."""
    for sub in ("lib", "lib64", "lib/x86_64-linux-gnu", "lib/aarch64-linux-gnu"):
        if list((prefix / sub).glob(f"lib{name}.so*")):
            return prefix / sub
    raise SystemExit(f"setup.py: lib{name}.so not found under {prefix}")


def closure_source_dir() -> pathlib.Path:
    """The C++ closure (closure.hpp, closure_impl.hpp, closure.cpp, the binding headers).

    In this package's source tree (``../src``) or, once installed, in
    ``share/nao_coop_kinematics/src`` of a prefix of $AMENT_PREFIX_PATH or of this file's.
    """
    here = pathlib.Path(__file__).resolve()
    candidates = [here.parents[1] / "src"]
    if len(here.parents) > 4:  # <prefix>/lib/pythonX.Y/site-packages/nao_coop_kinematics/native_build.py
        candidates.append(here.parents[4] / "share" / "nao_coop_kinematics" / "src")
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        if prefix:
            candidates.append(pathlib.Path(prefix) / "share" / "nao_coop_kinematics" / "src")
    for candidate in candidates:
        if (candidate / CLOSURE_HEADER).is_file():
            return candidate
    raise SystemExit(
        f"setup.py: nao_coop_kinematics' C++ closure ({CLOSURE_HEADER}) not found in "
        f"{', '.join(map(str, candidates))}; build nao_coop_kinematics first (colcon does)"
    )


def compile_in_parallel() -> None:
    """Compile the sources of an extension in parallel (pybind11's ParallelCompile): the
    kernels' .cpp files each take about a minute. $NAO_COOP_BUILD_JOBS sets how many at once
    (default: one per CPU; each needs about 2 GB of memory)."""
    from pybind11.setup_helpers import ParallelCompile

    ParallelCompile("NAO_COOP_BUILD_JOBS", default=0).install()


def kernel_extension(
    name: str, sources: list[pathlib.Path], headers: list[pathlib.Path], with_proxsuite: bool = False
) -> Extension:
    """A pybind11 module compiled with the closure's C++ against Pinocchio.

    Args:
        name: the module, e.g. ``nao_coop_kinematics.native``.
        sources: its own .cpp files (closure.cpp is added).
        headers: its own headers (the closure's are added), for setuptools' rebuild check.
        with_proxsuite: also against proxsuite's header-only C++ (the ``proxsuite`` wheel ships it).

    Returns:
        The Extension for setup(ext_modules=...).
    """
    import pybind11

    closure = closure_source_dir()
    pinocchio = find_prefix("include/pinocchio/multibody.hpp", "Pinocchio's C++ headers")
    eigen = find_prefix("include/eigen3/Eigen/Core", "Eigen")
    boost = find_prefix("include/boost/serialization/serialization.hpp", "Boost.Serialization")
    extra_includes = []
    if with_proxsuite:
        extra_includes.append(
            str(find_prefix("include/proxsuite/proxqp/dense/dense.hpp", "proxsuite's C++ headers") / "include")
        )
    library_dirs = sorted(
        {str(library_dir(pinocchio, "pinocchio_default")), str(library_dir(boost, "boost_serialization"))}
    )
    all_sources = sorted({str(p) for p in sources} | {str(closure / "closure.cpp")})
    return Extension(
        name,
        sources=all_sources,
        depends=sorted({str(p) for p in headers} | {str(p) for p in closure.glob("*.hpp")}),
        include_dirs=[
            str(closure),
            pybind11.get_include(),
            str(pinocchio / "include"),
            str(eigen / "include" / "eigen3"),
            str(boost / "include"),
            *extra_includes,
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
