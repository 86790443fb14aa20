"""Unit conversion of config values to SI, and back.

The config states the unit of each block explicitly (``units:``); only the units
listed here are understood, so that a typo is an error rather than a silent factor.
"""

from __future__ import annotations

import math

# factor such that value_SI = value * factor
_TO_SI: dict[str, float] = {
    "m": 1.0,
    "mm": 1e-3,
    "kg": 1.0,
    "g": 1e-3,
    "rad": 1.0,
    "deg": math.pi / 180.0,
    "s": 1.0,
    "rad/s": 1.0,
    "rpm": 2.0 * math.pi / 60.0,
    "Nm": 1.0,
    "mNm": 1e-3,
    "kg m^2": 1.0,
    "g mm^2": 1e-3 * 1e-6,
    "kg m": 1.0,
    "g mm": 1e-3 * 1e-3,
    "N m s/rad": 1.0,
}

# The physical quantity each unit measures, so that "length: kg" is refused.
_DIMENSION: dict[str, str] = {
    "m": "length",
    "mm": "length",
    "kg": "mass",
    "g": "mass",
    "rad": "angle",
    "deg": "angle",
    "s": "time",
    "rad/s": "angular_speed",
    "rpm": "angular_speed",
    "Nm": "torque",
    "mNm": "torque",
    "kg m^2": "inertia",
    "g mm^2": "inertia",
    "kg m": "first_moment",
    "g mm": "first_moment",
    "N m s/rad": "rotational_damping",
}


class UnitError(ValueError):
    """An unknown unit, or a unit of the wrong dimension."""


def known_units() -> list[str]:
    return sorted(_TO_SI)


def factor_to_si(unit: str, dimension: str | None = None) -> float:
    """Factor that converts a value in ``unit`` to SI; checks its dimension if given."""
    if unit not in _TO_SI:
        raise UnitError(f"unknown unit {unit!r} (known: {', '.join(known_units())})")
    if dimension is not None and _DIMENSION[unit] != dimension:
        raise UnitError(f"unit {unit!r} measures {_DIMENSION[unit]}, not {dimension}")
    return _TO_SI[unit]


def to_si(value: float, unit: str, dimension: str | None = None) -> float:
    return value * factor_to_si(unit, dimension)


def from_si(value: float, unit: str, dimension: str | None = None) -> float:
    return value / factor_to_si(unit, dimension)


# Characteristic length [m] scaling the moment (wrench) and linear-velocity (twist) rows of the
# rank and singularity tests, so that they do not depend on the unit of length (NAO's forearm).
LENGTH_SCALE = 0.1
