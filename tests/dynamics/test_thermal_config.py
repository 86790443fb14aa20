"""model/thermal_config.py: config/thermal/nao_t14.yaml loads; each mistake is one line naming file and key."""

from __future__ import annotations

import math
import pathlib

import numpy as np
import pytest
import yaml

from nao_coop_dynamics.model.motor_heat import heat_coefficient
from nao_coop_dynamics.model.thermal import steady_temperature
from nao_coop_dynamics.model.thermal_config import load_thermal_config, motor_of_joint, parse_thermal_config
from nao_coop_kinematics.model.robot_config import ConfigError

REPO = pathlib.Path(__file__).resolve().parents[2]
SHIPPED = REPO / "config" / "thermal" / "nao_t14.yaml"


@pytest.fixture
def raw():
    return yaml.safe_load(SHIPPED.read_text())


def expect_error(tmp_path, data, *fragments):
    path = tmp_path / "thermal.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError) as caught:
        load_thermal_config(path)
    message = str(caught.value)
    assert message.startswith(f"{path}: ") and "\n" not in message
    for fragment in fragments:
        assert fragment in message, message


def test_the_shipped_file_loads_and_says_its_values_are_assumed():
    thermal = load_thermal_config()
    assert pathlib.Path(thermal.source) == SHIPPED
    assert [m.motor for m in thermal.motors] == [1, 2, 3, 4, 5]
    assert "assumed" in thermal.provenance
    assert set(thermal.assumed) == {"r_th", "time_constant", "t_max", "t_ambient"}
    for motor in thermal.motors:
        assert motor.time_constant == pytest.approx(300.0) and motor.heat_capacity == pytest.approx(300.0 / 38.0)


def test_the_left_arm_uses_the_right_arms_motors():
    assert [motor_of_joint(j) for j in range(1, 11)] == [1, 2, 3, 4, 5, 1, 2, 3, 4, 5]
    model = load_thermal_config().joint_model()
    assert model.motors == 10
    np.testing.assert_array_equal(model.r_th[:5], model.r_th[5:])
    with pytest.raises(ValueError, match="joint 11"):
        motor_of_joint(11)


def test_table_4s_nominal_torque_is_continuous_under_the_assumed_values(config):
    """The cross-check the file states: the nominal torque's heat, 0.95 W, keeps a motor below its limit."""
    model = load_thermal_config().joint_model()
    heat = np.array([heat_coefficient(m) * m.nominal_torque_joint**2 for m in config.motors])
    assert heat == pytest.approx(0.954, abs=1e-3)
    assert np.all(steady_temperature(model, heat) < model.t_max)


def test_a_heat_capacity_may_be_given_instead_of_a_time_constant(raw):
    row = raw["motors"][2]
    del row["time_constant"]
    row["heat_capacity"] = 10.0
    motor = parse_thermal_config(raw, "x.yaml").motors[2]
    assert motor.heat_capacity == 10.0 and motor.time_constant == pytest.approx(380.0)


@pytest.mark.parametrize(
    "edit, fragments",
    [
        (lambda d: d.update(colour="red"), ("colour: unknown key",)),
        (lambda d: d["motors"][1].update(resistance=3), ("motors[1].resistance: unknown key",)),
        (lambda d: d["motors"].pop(3), ("motors: motor 4 missing",)),
        (lambda d: d.update(motors=d["motors"][:2]), ("motors: motors 3, 4, 5 missing",)),
        (lambda d: d["motors"][4].update(motor=2), ("motors[4].motor: motor 2 given twice",)),
        (lambda d: d["motors"][0].update(motor=6), ("motors[0].motor", "1..5")),
        (lambda d: d["motors"][0].update(r_th=-38.0), ("motors[0].r_th: must be positive",)),
        (lambda d: d["motors"][0].update(time_constant=0), ("motors[0].time_constant: must be positive",)),
        (lambda d: d["motors"][2].update(r_th=math.nan), ("motors[2].r_th: expected a finite number",)),
        (lambda d: d["motors"][2].update(t_max=math.inf), ("motors[2].t_max: expected a finite number",)),
        (lambda d: d["motors"][2].update(t_ambient="warm"), ("motors[2].t_ambient: expected a number",)),
        (lambda d: d["motors"][2].update(t_ambient=-300.0), ("below absolute zero",)),
        (lambda d: d["motors"][3].update(t_max=20.0), ("motors[3].t_max: must exceed t_ambient",)),
        (lambda d: d["motors"][3].update(heat_capacity=5.0), ("motors[3]: not both",)),
        (lambda d: d["motors"][3].pop("time_constant"), ("motors[3]: missing key: give one of heat_capacity",)),
        (lambda d: d["motors"][3].pop("t_max"), ("motors[3].t_max: missing key",)),
        (lambda d: d.pop("provenance"), ("provenance: missing key",)),
        (lambda d: d.update(assumed=["colour"]), ("assumed: expected a list",)),
        (lambda d: d.update(schema_version=2), ("schema_version: unsupported version 2",)),
        (lambda d: d.update(motors={"motor": 1}), ("motors: expected a list of 5 motors",)),
        (lambda d: d["motors"].__setitem__(0, [1, 2]), ("motors[0]: expected a mapping",)),
    ],
)
def test_each_mistake_is_one_line_naming_the_key(tmp_path, raw, edit, fragments):
    edit(raw)
    expect_error(tmp_path, raw, *fragments)


def test_a_file_that_is_not_a_mapping_or_not_there_is_one_line(tmp_path):
    expect_error(tmp_path, [1, 2], "<top>: expected a mapping")
    with pytest.raises(ConfigError, match="cannot read"):
        load_thermal_config(tmp_path / "none.yaml")
