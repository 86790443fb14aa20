"""Typed reading of a config mapping (YAML), each mistake one :class:`ConfigError` naming the file
and the key: numbers (or multiples of pi, or named values), integers, vectors, rows, units."""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from typing import Any

import numpy as np

from nao_coop_kinematics.model.units import UnitError, factor_to_si


class ConfigError(ValueError):
    """A config file that cannot describe the robot; the message names file and key."""


_PI_EXPR = re.compile(r"^\s*([+-]?)\s*(\d+(?:\.\d*)?)?\s*\*?\s*pi\s*(?:/\s*(\d+(?:\.\d*)?))?\s*$")


class ConfigReader:
    """Typed access into the mapping with error messages that name file and key."""

    def __init__(self, source: str, named: Mapping[str, float] | None = None):
        self.source = source
        self.named = dict(named or {})

    def fail(self, key: str, problem: str) -> ConfigError:
        return ConfigError(f"{self.source}: {key}: {problem}")

    def get(self, mapping: Any, key: str, where: str) -> Any:
        if not isinstance(mapping, Mapping):
            raise self.fail(where or "<top>", f"expected a mapping, got {type(mapping).__name__}")
        if key not in mapping:
            raise self.fail(join_key(where, key), "missing key")
        return mapping[key]

    def number(self, value: Any, where: str) -> float:
        if isinstance(value, bool):
            raise self.fail(where, f"expected a number, got {value!r}")
        if isinstance(value, (int, float)):
            number = float(value)
        elif isinstance(value, str) and value in self.named:
            number = self.named[value]
        elif isinstance(value, str) and (match := _PI_EXPR.match(value)):
            sign, coefficient, divisor = match.groups()
            number = (-1.0 if sign == "-" else 1.0) * float(coefficient or 1.0) * math.pi
            number /= float(divisor or 1.0)
        else:
            raise self.fail(where, f"expected a number, a multiple of pi or a named value, got {value!r}")
        if not math.isfinite(number):
            raise self.fail(where, f"not finite: {value!r}")
        return number

    def integer(self, value: Any, where: str) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(where, f"expected an integer, got {value!r}")
        return value

    def vector(self, value: Any, length: int, where: str) -> np.ndarray:
        if not isinstance(value, (list, tuple)) or len(value) != length:
            raise self.fail(where, f"expected a list of {length} numbers, got {value!r}")
        return np.array([self.number(v, f"{where}[{i}]") for i, v in enumerate(value)])

    def rows(self, value: Any, length: int, where: str) -> list[Mapping[str, Any]]:
        if not isinstance(value, list) or len(value) != length:
            got = len(value) if isinstance(value, list) else type(value).__name__
            raise self.fail(where, f"expected a list of {length} entries, got {got}")
        for i, row in enumerate(value):
            if not isinstance(row, Mapping):
                raise self.fail(f"{where}[{i}]", "expected a mapping")
        return value

    def unit_factor(self, block: Any, where: str, quantity: str, dimension: str) -> float:
        units = self.get(block, "units", where)
        unit = self.get(units, quantity, f"{where}.units")
        try:
            return factor_to_si(str(unit), dimension)
        except UnitError as error:
            raise self.fail(f"{where}.units.{quantity}", str(error)) from None

    def joint_index(self, row: Mapping[str, Any], key: str, expected: int, where: str) -> int:
        index = self.integer(self.get(row, key, where), f"{where}.{key}")
        if index != expected:
            raise self.fail(f"{where}.{key}", f"expected {expected} (rows in joint order), got {index}")
        return index


def join_key(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key
