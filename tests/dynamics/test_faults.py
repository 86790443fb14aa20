"""Motor faults (sim/faults.py): a cut or weak motor from a time on, the pure function and both
plants (exact, MuJoCo) applying it where a command enters them (plant.motor_torque)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.model.suite import grasped_suite_model, suite_object
from nao_coop_dynamics.sim.engines import make_plant
from nao_coop_dynamics.sim.faults import (
    TIME_TOLERANCE,
    MotorFault,
    apply_faults,
    motor_cut,
    motor_weak,
    parse_motor_fault,
)
from nao_coop_dynamics.sim.mujoco.mujoco_io import load_mujoco_settings
from nao_coop_dynamics.sim.plant import PlantMismatch, motor_torque

GRASP_NAO = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]  # config/suite.yaml
SIDES = [0.1, 0.05, 0.05]
ACTUATED = [0, 1, 2, 7]  # Table 2 no. 4
DT = 0.01

torques = st.lists(st.floats(-5.0, 5.0), min_size=10, max_size=10).map(np.array)


@given(tau=torques, joint=st.integers(0, 9), start=st.floats(0.0, 1.0), now=st.floats(0.0, 1.0))
def test_a_cut_motor_applies_nothing_from_its_time_and_the_others_are_untouched(tau, joint, start, now):
    out = apply_faults(tau, [motor_cut(joint, start)], now)
    others = [j for j in range(10) if j != joint]
    np.testing.assert_array_equal(out[others], tau[others])
    assert out[joint] == (0.0 if now >= start - TIME_TOLERANCE else tau[joint])  # steps sum to the fault's time


@given(tau=torques, joint=st.integers(0, 9), peak=st.floats(0.0, 3.0), lower=st.floats(0.0, 3.0))
def test_a_weak_motor_saturates_at_its_peak_and_the_lowest_of_two_holds(tau, joint, peak, lower):
    out = apply_faults(tau, [motor_weak(joint, 0.0, peak), motor_weak(joint, 0.0, lower)], 0.5)
    assert abs(out[joint]) <= min(peak, lower)
    assert out[joint] == np.clip(tau[joint], -min(peak, lower), min(peak, lower))


def test_no_fault_and_a_future_fault_change_nothing_and_the_input_is_not_written():
    tau = np.linspace(-1, 1, 10)
    kept = tau.copy()
    live, peak = np.ones(10, bool), np.full(10, 2.0)
    np.testing.assert_array_equal(motor_torque(tau, live, peak, 0.3), motor_torque(tau, live, peak, 0.3, ()))
    np.testing.assert_array_equal(apply_faults(tau, [motor_cut(3, 0.31)], 0.3), tau)
    assert apply_faults(tau, [motor_cut(3, 0.3)], 0.3 - 1e-12)[3] == 0.0  # a sum of steps lands on the fault's time
    np.testing.assert_array_equal(tau, kept)


@pytest.mark.parametrize(
    "args, match",
    [
        ((-1, 0.0), "0-based index"),
        ((1.5, 0.0), "0-based index"),
        ((2, float("nan")), "time must be finite"),
        ((2, 0.0, -0.1), "at least 0"),
        ((2, 0.0, float("nan")), "at least 0"),
    ],
)
def test_bad_faults_are_refused_with_their_reason(args, match):
    with pytest.raises(ValueError, match=match):
        MotorFault(*args)


JOINTS = [f"J{i}" for i in range(1, 11)]


@pytest.mark.parametrize(
    "text, fault",
    [("J3:1.5", motor_cut(2, 1.5)), ("10:0", motor_cut(9, 0.0)), (" 1:2:0.25 ", motor_weak(0, 2.0, 0.25))],
)
def test_a_motor_fault_parameter_names_its_joint_by_name_or_number(text, fault):
    assert parse_motor_fault(text, JOINTS) == fault


@pytest.mark.parametrize(
    "text, reason",
    [
        ("\u00b2:1", "unknown joint '\u00b2'"),  # "²".isdigit() is True, int("²") raises
        ("\u0661:1", "unknown joint '\u0661'"),  # an Arabic-Indic one: int() would read it as 1
        ("J1:\u0661", "must be numbers"),  # and float() too
        ("0:1", "unknown joint '0'"),
        ("J1:1:-1", "at least 0"),
        ("J1", "expected JOINT:T"),
    ],
)
def test_a_bad_motor_fault_parameter_is_one_line_naming_it(text, reason):
    with pytest.raises(ValueError) as error:
        parse_motor_fault(text, JOINTS)
    message = str(error.value)
    assert message.startswith(f"motor fault {text!r}") and reason in message and "\n" not in message


def test_a_fault_outside_the_robot_is_refused_by_the_mismatch():
    with pytest.raises(ValueError, match="joints 0-9"):
        PlantMismatch(faults=(motor_cut(10, 0.0),))
    assert PlantMismatch(faults=[motor_cut(1, 0.0)]).faults == (motor_cut(1, 0.0),)  # a list is kept as a tuple


@pytest.fixture(scope="module")
def arms(config):
    model, q = grasped_suite_model(config, GRASP_NAO, 0.2, SIDES)
    grasped, q_grasp = suite_object(config, GRASP_NAO, 0.2, SIDES)
    return q_grasp, grasped


def plant(config, arms, engine, faults):
    q_grasp, grasped = arms
    options = {"settings": load_mujoco_settings()} if engine == "mujoco" else {}
    return make_plant(engine, config, q_grasp, grasped, ACTUATED, PlantMismatch(faults=faults), **options)


@pytest.mark.parametrize("engine", ["exact", "mujoco"])
def test_both_plants_cut_and_weaken_a_motor_at_its_time(config, arms, engine):
    cut, weak = motor_cut(0, 2 * DT), motor_weak(2, 3 * DT, 0.2)
    faulty, nominal = plant(config, arms, engine, (cut, weak)), plant(config, arms, engine, ())
    tau = np.zeros(10)
    tau[ACTUATED] = [-1.0, -0.3, 0.9, 0.1]
    tau[5] = 1.0  # a passive joint: no motor torque whatever is asked
    for k in range(5):
        applied, expected = faulty.step(tau, DT).tau, nominal.step(tau, DT).tau
        if k < 2:
            np.testing.assert_array_equal(applied, expected)  # before the faults, the same plant
            continue
        assert applied[0] == 0.0 and applied[5] == 0.0
        assert applied[2] == (0.2 if k >= 3 else 0.9)
        np.testing.assert_array_equal(applied[[1, 7]], tau[[1, 7]])
    assert not np.allclose(faulty.q, nominal.q, atol=1e-6)  # the lost torque moved the arms


@pytest.mark.parametrize("engine", ["exact", "mujoco"])
def test_a_cut_motor_does_not_damp_either(config, arms, engine):
    p = plant(config, arms, engine, (motor_cut(1, 0.0),))
    p.set_state(p.q, np.full(10, 0.1))
    step = p.step_free(DT, 0.5, 1e-3)
    assert step.tau[1] == 0.0 and np.all(step.tau[[0, 2, 7]] != 0.0)
