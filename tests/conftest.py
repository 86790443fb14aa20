"""Shared fixtures. ``make test`` runs pytest inside ``source setup.bash``."""

from __future__ import annotations

import os
import pathlib
import random

import pytest
from hypothesis import settings

REPO = pathlib.Path(__file__).resolve().parents[1]

# ROS tests of this run talk only among themselves: a domain of their own, loopback only.
# Linux: domains above 101 put DDS ports in the ephemeral range (random clashes)
os.environ.setdefault("ROS_DOMAIN_ID", str(random.Random(os.getpid()).randint(1, 101)))
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")

# Hypothesis' 200 ms deadline is a timing assert: on a shared, loaded 2-core machine it fails
# cases that are merely slow. Correctness is what the properties test, so no deadline anywhere.
settings.register_profile("nao_coop", deadline=None)
settings.load_profile("nao_coop")


@pytest.fixture(scope="session")
def config():
    from nao_coop_kinematics.model.config_io import load_robot_config

    return load_robot_config()


@pytest.fixture(scope="session")
def model(config):
    from nao_coop_kinematics.model.model import build_model

    return build_model(config)


@pytest.fixture(scope="session")
def robot_yaml_text() -> str:
    return (REPO / "config" / "nao_t14.yaml").read_text()


@pytest.fixture
def suite(tmp_path):
    """The launch-free harness (tests/ros/harness.py); every node must exit 0 at the end."""
    from ros.harness import Suite

    s = Suite(tmp_path)
    yield s
    codes = s.close()
    assert all(code == 0 for code in codes.values()), codes
