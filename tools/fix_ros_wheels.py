#!/usr/bin/env python3
"""Make the ROS 2 Jazzy PyPI wheels usable for a local rosidl build.

Run with the venv's interpreter after ``pip install -r requirements.txt``.
It applies the fix of ``docs/ros2-from-pypi.md`` that touches files
(fix 3): the exported CMake targets of the message wheels name the wheel
builder's interpreter (``/opt/python/cpXY-cpXY/...``), so
``rosidl_generate_interfaces`` cannot find Python.h nor numpy's headers.
We rewrite those two paths to this interpreter's own, derived at run time.

Fixes 1, 2 and 4 live elsewhere: the explicit build family in
``requirements.txt``, the ``AMENT_PREFIX_PATH``/``CMAKE_PREFIX_PATH`` exports
in ``setup.bash`` and a well-formed maintainer e-mail in each package.xml.

Idempotent: a second run finds nothing to rewrite and touches no file
(so colcon sees no changed timestamps).
"""

from __future__ import annotations

import pathlib
import re
import sys
import sysconfig

import numpy

# The builder's prefix: /opt/python/<tag>, the tag being cp311-cp311, cp312-cp312, ...
_BUILDER = r"/opt/python/cp\d+-cp\d+t?"
_PY_INCLUDE = re.compile(_BUILDER + r"/include/python\d+\.\d+t?")
_NUMPY_INCLUDE = re.compile(_BUILDER + r"/lib/python\d+\.\d+t?/site-packages/numpy/_core/include")


def fix_file(path: pathlib.Path, py_include: str, numpy_include: str) -> bool:
    """Rewrite one CMake export file; return whether it changed."""
    text = path.read_text()
    fixed = _NUMPY_INCLUDE.sub(numpy_include, text)
    fixed = _PY_INCLUDE.sub(py_include, fixed)
    if fixed == text:
        return False
    path.write_text(fixed)
    return True


def main() -> int:
    prefix = pathlib.Path(sys.prefix)
    if prefix == pathlib.Path(sys.base_prefix):
        print("fix_ros_wheels: run me with the venv's python, not the system one", file=sys.stderr)
        return 2
    py_include = sysconfig.get_paths()["include"]
    numpy_include = numpy.get_include()
    for needed, what in (
        (py_include + "/Python.h", "Python headers"),
        (numpy_include + "/numpy/arrayobject.h", "numpy headers"),
    ):
        if not pathlib.Path(needed).is_file():
            print(f"fix_ros_wheels: {what} not found at {needed}", file=sys.stderr)
            return 2
    exports = sorted((prefix / "share").glob("*/cmake/*Export.cmake"))
    if not exports:
        print(f"fix_ros_wheels: no CMake exports under {prefix}/share: are the ROS wheels installed?", file=sys.stderr)
        return 2
    changed = [p for p in exports if fix_file(p, py_include, numpy_include)]
    print(
        f"fix_ros_wheels: {len(changed)} of {len(exports)} CMake exports rewritten "
        f"(Python include {py_include}, numpy include {numpy_include})"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
