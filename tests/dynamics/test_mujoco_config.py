"""config/mujoco.yaml: the shipped file loads; bad values are refused with one line naming file and key."""

from __future__ import annotations

import pathlib

import pytest
import yaml

from nao_coop_dynamics.sim.mujoco.mujoco_io import load_mujoco_settings
from nao_coop_kinematics.model.robot_config import ConfigError

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture
def raw():
    return yaml.safe_load((REPO / "config" / "mujoco.yaml").read_text())


def expect_error(tmp_path, data, *fragments):
    path = tmp_path / "mujoco.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError) as caught:
        load_mujoco_settings(path)
    message = str(caught.value)
    assert str(path) in message and "\n" not in message
    for fragment in fragments:
        assert fragment in message, message


def test_the_shipped_settings_load():
    settings = load_mujoco_settings()
    assert settings.timestep <= 0.001
    assert settings.weld_solref[0] >= 2 * settings.timestep
    assert settings.closure_warn < settings.closure_fail


@pytest.mark.parametrize(
    "key, value, fragments",
    [
        ("timestep", 0.002, ("timestep", "at most 1 ms")),
        ("timestep", -1.0, ("timestep", "positive")),
        ("integrator", "leapfrog", ("integrator", "unknown integrator")),
        ("schema_version", 2, ("schema_version", "unsupported")),
    ],
)
def test_bad_top_level_values(tmp_path, raw, key, value, fragments):
    raw[key] = value
    expect_error(tmp_path, raw, *fragments)


def test_bad_solver_parameters(tmp_path, raw):
    raw["weld"]["solref"] = [0.0005, 1.0]
    expect_error(tmp_path, raw, "weld.solref[0]", "below 2 timesteps")
    raw["weld"]["solref"] = [0.002, 1.0]
    raw["limit"]["solimp"] = [0.9, 1.5, 0.001, 0.5, 2]
    expect_error(tmp_path, raw, "limit.solimp", "(0, 1)")
    raw["limit"]["solimp"] = [0.9, 0.95, 0.001]
    expect_error(tmp_path, raw, "limit.solimp", "expected [d0")
    raw["limit"]["solimp"] = [0.9, 0.95, 0.001, 0.5, 2]
    raw["solver"]["iterations"] = 0
    expect_error(tmp_path, raw, "solver.iterations", "positive integer")


def test_closure_thresholds_ordered_and_present(tmp_path, raw):
    raw["closure"]["warn"] = 0.1
    expect_error(tmp_path, raw, "closure.fail", "must exceed closure.warn")
    del raw["closure"]["warn"]
    expect_error(tmp_path, raw, "closure.warn", "missing key")
