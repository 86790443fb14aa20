"""Shared fixtures. ``make test`` runs pytest inside ``source setup.bash``."""

from __future__ import annotations

import os
import pathlib
import random
import signal
import time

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

# Every process this run starts inherits the mark, so that one a test leaves behind is found
# even when it was re-parented (a node left running on a later test's domain is cross-talk).
MARK = f"NAO_COOP_TEST_RUN={os.getpid()}"
os.environ["NAO_COOP_TEST_RUN"] = str(os.getpid())
NODE_WORDS = ("/install/nao_coop_", "nao-coop", "nao_coop_")


def leftover_nodes() -> dict[int, str]:
    """This run's processes, other than pytest itself, that run nao-coop code: pid -> command line."""
    found = {}
    for entry in pathlib.Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) == os.getpid():
            continue
        try:
            if MARK.encode() not in (entry / "environ").read_bytes().split(b"\0"):
                continue
            command = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace").strip()
        except OSError:  # gone, or not ours
            continue
        if any(word in command for word in NODE_WORDS):
            found[int(entry.name)] = command
    return found


@pytest.fixture(autouse=True)
def no_node_left_running():
    """A test ends with none of its nodes running: what it started, it stops (waits up to 10 s)."""
    yield
    deadline = time.monotonic() + 10.0
    while (left := leftover_nodes()) and time.monotonic() < deadline:
        time.sleep(0.05)
    for pid in left:
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass
    assert not left, f"processes left running by this test (killed): {left}"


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
    failed = {label: code for label, code in codes.items() if code != 0}
    # the log of each that failed: a crash at shutdown is otherwise a bare exit code in CI
    assert not failed, f"{codes}\n" + "\n".join(f"--- {k}\n{s.log(k)[-4000:]}" for k in failed)
