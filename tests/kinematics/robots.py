"""The shipped robot descriptions, loaded once per test session (tests across robots)."""

from __future__ import annotations

import functools
import pathlib
import re

from nao_coop_kinematics.model.arm_pair import ArmPair, build_arm_pair
from nao_coop_kinematics.model.robot_description import RobotDescription, load_description

CONFIG = pathlib.Path(__file__).resolve().parents[2] / "config"
SHIPPED = sorted(p.stem for p in (CONFIG / "robots").glob("*.yaml"))


@functools.cache
def description(name: str) -> RobotDescription:
    return load_description(name, CONFIG)


@functools.cache
def pair(name: str) -> ArmPair:
    return build_arm_pair(description(name))


def heavier(text: str, factor: float = 1.01) -> str:
    """A URDF with its last ``<mass value=...>`` times ``factor`` (a link of the second arm; the
    first may be the base's, which no chain joint moves)."""
    match = list(re.finditer(r'<mass value="([^"]+)"', text))[-1]
    return text[: match.start(1)] + repr(float(match.group(1)) * factor) + text[match.end(1) :]
