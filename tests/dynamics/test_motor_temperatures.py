"""The motors' temperatures at run time (runtime/motor_temperatures.py): the per-cycle update is the
thermal model's exact step under the command held, cools past the hold, and /diagnostics' part
says OK, WARN and ERROR at the right levels and reads back."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.model.motor_heat import heat_coefficients, joule_heat
from nao_coop_dynamics.model.suite import load_suite
from nao_coop_dynamics.model.thermal import ThermalState, advance
from nao_coop_dynamics.model.thermal_config import load_thermal_config
from nao_coop_dynamics.runtime.motor_temperatures import (
    Level,
    MotorTemperatures,
    parse_temperatures,
    temperature_key,
    thermal_status,
)

CONFIG, _ = load_suite()
MODEL = load_thermal_config().joint_model()
HEAT = heat_coefficients(CONFIG.motors)
NAMES = CONFIG.joint_names
HOLD = 0.03


def estimator() -> MotorTemperatures:
    return MotorTemperatures(MODEL, HEAT, HOLD)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(-2.0, 2.0), min_size=10, max_size=10), st.floats(1e-3, HOLD), st.integers(1, 50))
def test_cycles_follow_the_model_exactly_under_the_command_held(tau, dt, cycles):
    tau = np.array(tau)
    estimate, state = estimator(), ThermalState(0.0, MODEL.t_ambient)
    estimate.update(0.0, tau)
    for k in range(1, cycles + 1):
        estimate.update(k * dt, tau)
        state = advance(MODEL, state, joule_heat(tau, HEAT), k * dt)
    np.testing.assert_allclose(estimate.temperature, state.temperature, rtol=0, atol=1e-9)


def test_the_first_update_only_starts_the_clock_and_a_passive_joint_stays_cold():
    estimate = estimator()
    np.testing.assert_array_equal(estimate.update(5.0, np.ones(10)), MODEL.t_ambient)
    tau = np.zeros(10)
    tau[0] = 1.0
    estimate.update(5.0, tau)
    after = estimate.update(5.02, tau)
    assert after[0] > MODEL.t_ambient[0] and np.all(after[1:] == MODEL.t_ambient[1:])


def test_past_the_hold_the_command_acts_for_the_hold_only_then_the_motors_cool():
    tau = np.full(10, 1.0)
    estimate = estimator()
    estimate.update(0.0, tau)
    estimate.update(10.0, tau)  # no cycle for 10 s (stale input)
    heated = advance(MODEL, ThermalState(0.0, MODEL.t_ambient), joule_heat(tau, HEAT), HOLD)
    cooled = advance(MODEL, heated, np.zeros(10), 10.0)
    np.testing.assert_allclose(estimate.temperature, cooled.temperature, atol=1e-9)


def test_time_going_back_keeps_the_heat():
    tau = np.full(10, 1.0)
    estimate = estimator()
    for t in (0.0, 0.01, 0.02):
        estimate.update(t, tau)
    hot = estimate.temperature.copy()
    estimate.update(0.0, tau)  # a restarted driver
    np.testing.assert_array_equal(estimate.temperature, hot)


@pytest.mark.parametrize(
    "hottest, level, words",
    [(60.0, Level.OK, ""), (76.0, Level.WARN, "9.0 K below its limit 85 C"), (85.0, Level.ERROR, "at its limit")],
)
def test_the_status_levels(hottest, level, words):
    temperature = np.full(10, 30.0)
    temperature[3] = hottest
    status = thermal_status(NAMES, temperature, MODEL.t_max, 10.0)
    assert status.level == level and words in status.message
    assert (NAMES[3] in status.message) == (level != Level.OK)
    assert len(status.values) == 10 and status.values[3] == (temperature_key(NAMES[3]), f"{hottest:.2f}")


def test_the_values_read_back_and_a_missing_or_bad_one_is_none():
    temperature = np.linspace(25.0, 80.0, 10)
    values = dict(thermal_status(NAMES, temperature, MODEL.t_max, 5.0).values)
    np.testing.assert_allclose(parse_temperatures(NAMES, values), temperature, atol=0.005)
    assert parse_temperatures(NAMES, {k: v for k, v in values.items() if NAMES[0] not in k}) is None
    assert parse_temperatures(NAMES, {**values, temperature_key(NAMES[1]): "nan"}) is None
    assert parse_temperatures(NAMES, {**values, temperature_key(NAMES[1]): "hot"}) is None


def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match="9 heat coefficients for 10 motors"):
        MotorTemperatures(MODEL, HEAT[:9], HOLD)
    with pytest.raises(ValueError, match="hold must be positive"):
        MotorTemperatures(MODEL, HEAT, 0.0)


def test_the_suites_estimate_is_the_shipped_thermal_file_and_the_robots_motors():
    suite = MotorTemperatures.of_suite(CONFIG, "", HOLD)
    mine = estimator()
    tau = np.linspace(-1.0, 1.0, len(NAMES))
    for t in (0.0, 0.01, 0.02):
        np.testing.assert_array_equal(suite.update(t, tau), mine.update(t, tau))
    assert suite.hold == HOLD
