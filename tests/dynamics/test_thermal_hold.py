"""study/thermal_hold.py: the hold study on NAO's suite configuration, and its pieces against the closed form."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from nao_coop_dynamics.cli.suite_params import controller_parameters
from nao_coop_dynamics.control.thermal_rotation import RotationSettings
from nao_coop_dynamics.model.motor_heat import heat_coefficients, joule_heat
from nao_coop_dynamics.model.suite import suite_dynamics
from nao_coop_dynamics.model.thermal import ThermalModel
from nao_coop_dynamics.model.thermal_config import load_thermal_config
from nao_coop_dynamics.study.study import admissible_schemes
from nao_coop_dynamics.study.thermal_hold import (
    fixed_hold,
    hold_schemes,
    hold_study,
    hold_text,
    rotation_hold,
    thermal_record,
)
from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.schemes import SchemeTable


@pytest.fixture(scope="module")
def suite_hold(config, model):
    """The candidates of a hold at the suite's grasp with its box (config/suite.yaml), and the joints' motors."""
    table = SchemeTable(load_table2())
    params = dataclasses.asdict(controller_parameters(None, config, table))
    dynamics = suite_dynamics(config, params["grasp_nao"], params["object_mass"], params["object_sides"], True)
    q = config.from_nao(np.asarray(params["grasp_nao"]))
    admissible = admissible_schemes(model, config)
    candidates, skipped = hold_schemes(dynamics, q, admissible, table, heat_coefficients(config.motors))
    start = [c.scheme for c in candidates].index(table.parse(params["initial_scheme"]))
    return candidates, skipped, admissible, start, load_thermal_config().joint_model()


def test_the_candidates_are_the_admissible_schemes_regular_at_the_grasp(config, suite_hold):
    candidates, skipped, admissible, _, _ = suite_hold
    assert len(candidates) + len(skipped) == len(admissible)
    assert {s for s, _ in skipped} | {c.scheme for c in candidates} == set(admissible)
    assert all(status in ("singular", "near_singular") for _, status in skipped)
    coefficients = heat_coefficients(config.motors)
    for c in candidates:
        np.testing.assert_array_equal(c.power, joule_heat(c.tau, coefficients))
        assert np.all(c.tau[c.scheme.dependent] == 0.0) and np.all(np.isfinite(c.tau))


def test_one_candidate_rotated_is_the_scheme_held_alone(suite_hold):
    candidates, _, _, start, model = suite_hold
    alone = fixed_hold(model, candidates[start].power)
    assert math.isfinite(alone.time_to_limit) and alone.first_motor is not None
    run = rotation_hold(model, candidates[start].power[None, :], 3600.0, 0, RotationSettings(period=7.0))
    assert run.held == pytest.approx(alone.time_to_limit, rel=1e-12)
    assert run.limit_motor == alone.first_motor
    assert run.peak[alone.first_motor] == pytest.approx(model.t_max[alone.first_motor])
    assert len(run.segments) == 1 and run.segments[0].start == 0.0 and run.segments[0].end == run.held


def test_the_suites_scheme_overheats_in_ten_minutes_but_the_rotation_holds_them(suite_hold):
    """Issue 27's test at model level: the suite's scheme (no. 4) alone overheats a motor within
    10 minutes; the rotation from it keeps every motor below its limit for the whole hold."""
    candidates, _, _, start, model = suite_hold
    assert fixed_hold(model, candidates[start].power).time_to_limit < 600.0
    run = rotation_hold(model, np.array([c.power for c in candidates]), 600.0, start)
    assert run.held == 600.0 and run.limit_motor is None
    assert np.all(run.peak < model.t_max)
    assert run.segments[0].candidate == start and len(run.segments) >= 2


def test_the_record_lists_every_scheme_longest_hold_first_and_its_schedule_tiles_the_hold(suite_hold):
    candidates, _, _, start, model = suite_hold
    record = json.loads(json.dumps(hold_study(candidates, model, [f"j{k}" for k in range(1, 11)], 600.0, start)))
    rows = record["schemes"]
    assert len(rows) == len(candidates)
    times = [math.inf if r["time_to_limit_s"] is None else r["time_to_limit_s"] for r in rows]
    assert times == sorted(times, reverse=True)
    assert record["whole_horizon"] == sum(t > 600.0 for t in times)
    for row in rows:
        assert (row["first_motor"] is None) == (row["time_to_limit_s"] is None)
        assert row["hottest_steady_c"] == max(row["steady_temperature_c"])
    schedule = record["rotation"]["schedule"]
    assert schedule[0]["from_s"] == 0.0 and schedule[-1]["to_s"] == record["rotation"]["held_s"]
    assert all(a["to_s"] == b["from_s"] for a, b in zip(schedule, schedule[1:]))
    assert record["rotation"]["switches"] == len(schedule) - 1
    text = hold_text(record)
    assert "never" in text and f"rotation from {schedule[0]['mask']}" in text


def test_a_hold_that_reaches_a_limit_names_the_motor():
    model = ThermalModel(r_th=[10.0, 10.0], heat_capacity=[10.0, 10.0], t_ambient=[25.0, 25.0], t_max=[85.0, 85.0])
    power = np.array([[0.0, 8.0]])
    alone = fixed_hold(model, power[0])
    assert alone.first_motor == 1 and alone.time_to_limit == pytest.approx(100.0 * math.log(80.0 / 20.0))
    assert fixed_hold(model, np.array([1.0, 1.0])).first_motor is None
    run = rotation_hold(model, power, 600.0)
    assert run.limit_motor == 1 and run.held == pytest.approx(alone.time_to_limit)


def test_the_thermal_record_says_where_the_values_come_from():
    record = thermal_record(load_thermal_config())
    assert record["assumed"] and "assumed" in record["provenance"]
    assert [m["motor"] for m in record["motors"]] == [1, 2, 3, 4, 5]
    assert record["motors"][0]["time_constant"] == pytest.approx(300.0)
