"""model/thermal.py: the exact step, the steady state and the time to a limit of the first-order model."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from nao_coop_dynamics.model.thermal import (
    ThermalModel,
    ThermalState,
    advance,
    ambient_state,
    steady_temperature,
    time_to_limit,
    time_to_reach,
)


def motors(r_th=(38.0, 20.0), capacity=(8.0, 2.0), ambient=(25.0, 30.0), limit=(85.0, 100.0)) -> ThermalModel:
    return ThermalModel(r_th=r_th, heat_capacity=capacity, t_ambient=ambient, t_max=limit)


@st.composite
def one_motor(draw):
    ambient = draw(st.floats(-20.0, 60.0))
    return ThermalModel(
        r_th=[draw(st.floats(1.0, 200.0))],
        heat_capacity=[draw(st.floats(0.1, 100.0))],
        t_ambient=[ambient],
        t_max=[ambient + draw(st.floats(5.0, 150.0))],
    )


def test_the_exact_step_is_the_odes_solution():
    model = motors()
    power = np.array([1.2, 0.4])
    start = ThermalState(2.0, [40.0, 31.0])

    def ode(_, temperature):
        return (power - (temperature - model.t_ambient) / model.r_th) / model.heat_capacity

    solution = solve_ivp(ode, (2.0, 302.0), start.temperature, rtol=1e-11, atol=1e-11, dense_output=True)
    for now in (2.0, 2.5, 40.0, 302.0):
        np.testing.assert_allclose(advance(model, start, power, now).temperature, solution.sol(now), atol=1e-7)


@given(model=one_motor(), power=st.floats(0.0, 5.0), t0=st.floats(-50.0, 50.0), split=st.floats(0.0, 1.0))
def test_two_steps_are_one_step(model, power, t0, split):
    start = ThermalState(0.0, [t0])
    whole = advance(model, start, [power], 100.0)
    halves = advance(model, advance(model, start, [power], 100.0 * split), [power], 100.0)
    np.testing.assert_allclose(halves.temperature, whole.temperature, rtol=1e-12, atol=1e-9)


def test_the_steady_state_is_reached_and_kept():
    model = motors()
    power = np.array([1.0, 2.0])
    steady = steady_temperature(model, power)
    np.testing.assert_allclose(steady, [25.0 + 38.0, 30.0 + 40.0])
    at_steady = advance(model, ThermalState(0.0, steady), power, 1e4)
    np.testing.assert_allclose(at_steady.temperature, steady, rtol=1e-14)
    cold = advance(model, ambient_state(model), power, 1e5)  # 300 and 40 time constants
    np.testing.assert_allclose(cold.temperature, steady, rtol=1e-12)
    np.testing.assert_allclose(steady_temperature(model, np.zeros((3, 2))), np.tile(model.t_ambient, (3, 1)))


def euler_time_to(model: ThermalModel, temperature: float, power: float, level: float, dt: float) -> float:
    """The first time a fine explicit Euler integration reaches ``level`` (inf after 30 time constants)."""
    r, c, ambient = model.r_th[0], model.heat_capacity[0], model.t_ambient[0]
    t, horizon = 0.0, 30 * r * c
    while temperature < level:
        temperature += dt * (power - (temperature - ambient) / r) / c
        t += dt
        if t > horizon:
            return math.inf
    return t


@given(model=one_motor(), over=st.floats(1.05, 4.0), start=st.floats(0.0, 0.9))
def test_the_time_to_a_limit_is_that_of_a_fine_euler_integration(model, over, start):
    ambient, limit, r = model.t_ambient[0], model.t_max[0], model.r_th[0]
    power = over * (limit - ambient) / r  # a steady temperature above the limit
    temperature = ambient + start * (limit - ambient)
    closed = time_to_limit(model, [temperature], [power])[0]
    dt = model.time_constant[0] * 1e-4
    assert closed == pytest.approx(euler_time_to(model, temperature, power, limit, dt), rel=2e-3, abs=2 * dt)


@given(model=one_motor(), below=st.floats(0.0, 1.0))
def test_a_motor_whose_steady_state_is_at_most_the_limit_never_reaches_it(model, below):
    power = below * (model.t_max[0] - model.t_ambient[0]) / model.r_th[0]
    assert time_to_limit(model, model.t_ambient, [power])[0] == math.inf


def test_at_or_over_a_level_it_is_reached_now_and_the_times_broadcast_over_schemes():
    model = motors()
    temperature = np.array([85.0, 40.0])
    times = time_to_limit(model, temperature, np.array([[0.0, 0.0], [3.0, 4.0]]))
    assert times.shape == (2, 2)
    assert times[0, 0] == 0.0 and times[1, 0] == 0.0  # at its limit, whatever the power
    assert times[0, 1] == math.inf
    tau = 20.0 * 2.0
    assert times[1, 1] == pytest.approx(tau * math.log((30 + 80 - 40) / (30 + 80 - 100)))  # T_ss 110 C
    assert time_to_reach(model, temperature, [0.0, 3.0], [90.0, 40.0]).tolist() == [math.inf, 0.0]


@pytest.mark.parametrize(
    "kwargs, fragment",
    [
        ({"r_th": (0.0, 1.0)}, "r_th must be positive"),
        ({"capacity": (-1.0, 1.0)}, "heat_capacity must be positive"),
        ({"ambient": (float("nan"), 25.0)}, "t_ambient must be finite"),
        ({"limit": (20.0, 100.0)}, "t_ambient < t_max"),
        ({"r_th": (1.0, 1.0, 1.0)}, "one length"),
    ],
)
def test_bad_parameters_are_refused(kwargs, fragment):
    with pytest.raises(ValueError, match=fragment):
        motors(**kwargs)


def test_bad_steps_are_refused_and_states_are_frozen():
    model = motors()
    state = ambient_state(model, 5.0)
    with pytest.raises(ValueError, match="time went back"):
        advance(model, state, [0.0, 0.0], 4.0)
    with pytest.raises(ValueError, match=">= 0 W"):
        advance(model, state, [-1.0, 0.0], 6.0)
    with pytest.raises(ValueError, match="end with 2 motors"):
        advance(model, state, [1.0], 6.0)
    with pytest.raises(ValueError, match="finite"):
        ThermalState(0.0, [float("nan")])
    with pytest.raises(ValueError):
        state.temperature[0] = 0.0
    with pytest.raises(AttributeError):
        state.t = 1.0
