"""bin/nao-coop outside the environment of setup.bash: one line naming what to do, exit 1.

Subprocesses with a clean environment (what a fresh shell has), on the real checkout and on
copies of the wrapper in a scratch tree (not set up, not built, sourced before the build).
"""

from __future__ import annotations

import os
import pathlib
import shutil
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[1]
WRAPPER = REPO / "bin" / "nao-coop"
CLI = pathlib.Path("ros2_ws/install/nao_coop_dynamics/lib/nao_coop_dynamics/nao-coop")


def clean_env(**extra: str) -> dict[str, str]:
    env = {key: os.environ[key] for key in ("HOME", "LANG", "USER") if key in os.environ}
    env.update(PATH="/usr/local/bin:/usr/bin:/bin", **extra)
    return env


def run(wrapper: pathlib.Path, *args: str, env: dict[str, str]) -> subprocess.CompletedProcess:
    return subprocess.run([str(wrapper), *args], env=env, capture_output=True, text=True, timeout=60, check=False)


def assert_one_line(result: subprocess.CompletedProcess, *fragments: str) -> None:
    assert result.returncode == 1, (result.returncode, result.stdout, result.stderr)
    assert result.stdout == ""
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("nao-coop: "), result.stderr
    assert "Traceback" not in result.stderr
    for fragment in fragments:
        assert fragment in lines[0], lines[0]


@pytest.fixture
def tree(tmp_path):
    """A scratch checkout holding only the wrapper."""
    (tmp_path / "bin").mkdir()
    shutil.copy2(WRAPPER, tmp_path / "bin" / "nao-coop")
    return tmp_path


def test_real_checkout_without_source_setup_bash():
    assert_one_line(run(WRAPPER, "summary", env=clean_env()), "source", "setup.bash")


def test_another_checkouts_environment_is_not_taken(tree):
    (tree / ".venv").symlink_to(REPO / ".venv")
    fake = tree / CLI
    fake.parent.mkdir(parents=True)
    fake.write_text("#!/bin/sh\necho ran\n")
    fake.chmod(0o755)
    other = clean_env(NAO_COOP_ROOT=str(REPO), AMENT_PREFIX_PATH=str(REPO / "ros2_ws/install/nao_coop_dynamics"))
    assert_one_line(run(tree / "bin" / "nao-coop", env=other), f"source {tree.resolve()}/setup.bash")


def test_before_make_setup(tree):
    assert_one_line(run(tree / "bin" / "nao-coop", "summary", env=clean_env()), "not set up", "make setup")


def test_without_the_colcon_install(tree):
    (tree / ".venv").symlink_to(REPO / ".venv")
    # even with the variables of setup.bash set, a missing install is named
    env = clean_env(NAO_COOP_ROOT=str(tree), AMENT_PREFIX_PATH=f"{tree}/ros2_ws/install/nao_coop_dynamics")
    assert_one_line(run(tree / "bin" / "nao-coop", "summary", env=env), "not built", "make build")


def test_sourced_before_the_first_build_and_then_built(tree):
    (tree / ".venv").symlink_to(REPO / ".venv")
    fake = tree / CLI
    fake.parent.mkdir(parents=True)
    fake.write_text('#!/bin/sh\necho "ran $*"\n')
    fake.chmod(0o755)
    stale = clean_env(NAO_COOP_ROOT=str(tree), AMENT_PREFIX_PATH=str(REPO / ".venv"))
    assert_one_line(run(tree / "bin" / "nao-coop", env=stale), "again")
    # with the overlay in the environment, the installed CLI runs with the arguments as given
    fresh = dict(stale, AMENT_PREFIX_PATH=f"{tree}/ros2_ws/install/nao_coop_dynamics:{REPO / '.venv'}")
    result = run(tree / "bin" / "nao-coop", "schemes", "--format", "json", env=fresh)
    assert (result.returncode, result.stdout, result.stderr) == (0, "ran schemes --format json\n", "")


@pytest.mark.skipif(not (REPO / CLI).is_file(), reason="workspace not built (make build)")
def test_after_source_setup_bash_it_runs():
    result = subprocess.run(
        ["bash", "-c", "source setup.bash && nao-coop --help"],
        cwd=REPO,
        env=clean_env(),
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    assert "usage" in result.stdout.lower()
