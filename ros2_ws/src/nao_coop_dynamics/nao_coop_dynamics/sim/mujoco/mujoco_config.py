"""The MuJoCo plant's numerics from ``config/mujoco.yaml``, validated. Pure (no I/O).

:func:`parse_mujoco_settings` turns the mapping read from the file into
:class:`MujocoSettings` or raises ``ConfigError`` naming the file and the key, as the
robot config does. The robot itself is not here: it comes from ``nao_t14.yaml``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from nao_coop_kinematics.model.robot_config import ConfigError

INTEGRATORS = ("Euler", "RK4", "implicit", "implicitfast")
SOLVERS = ("PGS", "CG", "Newton")


@dataclass(frozen=True)
class MujocoSettings:
    timestep: float  # s, the longest substep
    integrator: str
    solver: str
    iterations: int
    tolerance: float
    weld_solref: tuple[float, float]
    weld_solimp: tuple[float, float, float, float, float]
    limit_solref: tuple[float, float]
    limit_solimp: tuple[float, float, float, float, float]
    closure_warn: float  # m and rad, norm of log6 between the hands' grasp frames
    closure_fail: float


def _fail(source: str, key: str, problem: str) -> ConfigError:
    return ConfigError(f"{source}: {key}: {problem}")


def _get(source: str, mapping: Any, key: str, where: str = "") -> Any:
    full = f"{where}.{key}" if where else key
    if not isinstance(mapping, Mapping):
        raise _fail(source, where or "<top>", f"expected a mapping, got {type(mapping).__name__}")
    if key not in mapping:
        raise _fail(source, full, "missing key")
    return mapping[key]


def _positive(source: str, value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise _fail(source, where, f"expected a positive number, got {value!r}")
    return float(value)


def _solref(source: str, value: Any, where: str, timestep: float) -> tuple[float, float]:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise _fail(source, where, f"expected [time constant, damping ratio], got {value!r}")
    time_constant = _positive(source, value[0], f"{where}[0]")
    ratio = _positive(source, value[1], f"{where}[1]")
    if time_constant < 2 * timestep:
        # MuJoCo clamps a shorter one silently: say so instead
        raise _fail(
            source, f"{where}[0]", f"time constant {time_constant:g} s is below 2 timesteps ({2 * timestep:g} s)"
        )
    return time_constant, ratio


def _solimp(source: str, value: Any, where: str) -> tuple[float, float, float, float, float]:
    if not isinstance(value, (list, tuple)) or len(value) != 5:
        raise _fail(source, where, f"expected [d0, dwidth, width, midpoint, power], got {value!r}")
    numbers = tuple(_positive(source, v, f"{where}[{i}]") for i, v in enumerate(value))
    d0, dwidth, _, midpoint, power = numbers
    if not (d0 < 1.0 and dwidth < 1.0 and midpoint < 1.0):
        raise _fail(source, where, f"d0, dwidth and midpoint must lie in (0, 1), got {list(value)}")
    if power < 1.0:
        raise _fail(source, f"{where}[4]", f"power must be at least 1, got {power}")
    return numbers  # type: ignore[return-value]


def parse_mujoco_settings(data: Any, source: str) -> MujocoSettings:
    """Validate the mapping of ``mujoco.yaml``.

    Args:
        data: the mapping read from the file.
        source: the file's name, for the error messages.

    Returns:
        The settings; raises ``ConfigError`` naming ``source`` and the key otherwise.
    """
    if not isinstance(data, Mapping):
        raise _fail(source, "<top>", "expected a mapping at the top of the file")
    version = _get(source, data, "schema_version")
    if version != 1 or isinstance(version, bool):
        raise _fail(source, "schema_version", f"unsupported version {version!r} (this code reads 1)")
    timestep = _positive(source, _get(source, data, "timestep"), "timestep")
    if timestep > 0.001:
        raise _fail(source, "timestep", f"must be at most 1 ms (the substep bound), got {timestep:g} s")
    integrator = _get(source, data, "integrator")
    if integrator not in INTEGRATORS:
        raise _fail(source, "integrator", f"unknown integrator {integrator!r} (known: {', '.join(INTEGRATORS)})")
    solver_block = _get(source, data, "solver")
    solver = _get(source, solver_block, "type", "solver")
    if solver not in SOLVERS:
        raise _fail(source, "solver.type", f"unknown solver {solver!r} (known: {', '.join(SOLVERS)})")
    iterations = _get(source, solver_block, "iterations", "solver")
    if isinstance(iterations, bool) or not isinstance(iterations, int) or iterations < 1:
        raise _fail(source, "solver.iterations", f"expected a positive integer, got {iterations!r}")
    tolerance = _positive(source, _get(source, solver_block, "tolerance", "solver"), "solver.tolerance")
    weld, limit = _get(source, data, "weld"), _get(source, data, "limit")
    closure = _get(source, data, "closure")
    warn = _positive(source, _get(source, closure, "warn", "closure"), "closure.warn")
    fail = _positive(source, _get(source, closure, "fail", "closure"), "closure.fail")
    if not warn < fail:
        raise _fail(source, "closure.fail", f"must exceed closure.warn ({fail:g} <= {warn:g})")
    return MujocoSettings(
        timestep=timestep,
        integrator=str(integrator),
        solver=str(solver),
        iterations=iterations,
        tolerance=tolerance,
        weld_solref=_solref(source, _get(source, weld, "solref", "weld"), "weld.solref", timestep),
        weld_solimp=_solimp(source, _get(source, weld, "solimp", "weld"), "weld.solimp"),
        limit_solref=_solref(source, _get(source, limit, "solref", "limit"), "limit.solref", timestep),
        limit_solimp=_solimp(source, _get(source, limit, "solimp", "limit"), "limit.solimp"),
        closure_warn=warn,
        closure_fail=fail,
    )
