"""The shipped robot descriptions, loaded once per test session (tests across robots)."""

from __future__ import annotations

import functools
import pathlib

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
