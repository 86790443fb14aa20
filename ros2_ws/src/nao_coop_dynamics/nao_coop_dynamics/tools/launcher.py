"""``nao-coop run PKG EXECUTABLE [args]``: start a node as ``ros2 run`` does.

The executable is ``<prefix>/lib/<PKG>/<EXECUTABLE>`` of the prefix where the ament index
registers PKG (``share/ament_index/resource_index/packages/<PKG>``), the prefixes being
those of ``AMENT_PREFIX_PATH`` in order; the process is replaced by it (``exec``), so that
signals and the exit code are the node's own.
"""

from __future__ import annotations

import os
import pathlib

MARKER = pathlib.Path("share", "ament_index", "resource_index", "packages")


class LaunchError(ValueError):
    """No such package or executable: the message says what there is."""


def package_prefix(package: str, prefix_path: str) -> pathlib.Path:
    """The install prefix of ``package``: the first prefix of ``prefix_path`` (os.pathsep
    separated, as AMENT_PREFIX_PATH) whose ament index lists it."""
    prefixes = [pathlib.Path(p) for p in prefix_path.split(os.pathsep) if p]
    if not prefixes:
        raise LaunchError("AMENT_PREFIX_PATH is empty: source setup.bash first")
    for prefix in prefixes:
        if (prefix / MARKER / package).is_file():
            return prefix
    raise LaunchError(
        f"package {package!r} not found in AMENT_PREFIX_PATH ({len(prefixes)} prefixes; "
        f"built? run make build and source setup.bash)"
    )


def executables(package: str, prefix: pathlib.Path) -> list[str]:
    """The executables that ``ros2 run`` would offer for ``package``."""
    directory = prefix / "lib" / package
    if not directory.is_dir():
        return []
    return sorted(p.name for p in directory.iterdir() if p.is_file() and os.access(p, os.X_OK))


def find_executable(package: str, name: str, prefix_path: str) -> pathlib.Path:
    """The path of ``name`` of ``package``.

    Args:
        package: the ROS package, e.g. ``nao_coop_dynamics``.
        name: the executable, e.g. ``controller``.
        prefix_path: the prefixes to search (AMENT_PREFIX_PATH).

    Returns:
        The executable's path.
    """
    prefix = package_prefix(package, prefix_path)
    available = executables(package, prefix)
    if name not in available:
        raise LaunchError(f"no executable {name!r} in package {package!r} (it has: {', '.join(available) or 'none'})")
    return prefix / "lib" / package / name


def exec_node(package: str, name: str, args: list[str]) -> None:
    """Replace this process by the node (returns only by raising LaunchError)."""
    path = find_executable(package, name, os.environ.get("AMENT_PREFIX_PATH", ""))
    os.execv(path, [str(path), *args])
