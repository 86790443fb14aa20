"""The driver's plant at its fixed rate (stepper.py): the step's verdict and log lines, the
torque the motors report, NAO's joint stops, simulated time; on a scripted plant, then on the
exact engine."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.model.suite import load_suite
from nao_coop_dynamics.sim.plant import EXACT_CLOSURE_FAIL, EXACT_CLOSURE_WARN, PlantStep
from nao_coop_dynamics.sim.stepper import Stepper, plant_mismatch, suite_stepper
from nao_coop_kinematics.closure.sampling import random_grasp

RATE = 100.0
ACTUATED = [0, 1, 2, 7]  # Table 2 no. 4


class ScriptedPlant:
    """A plant whose steps end where it is told (``next_q``, ``next_qd``, ``residual``)."""

    closure_warn, closure_fail = EXACT_CLOSURE_WARN, EXACT_CLOSURE_FAIL

    def __init__(self, engine: str, q: np.ndarray):
        self.engine, self.q, self.qd, self.t = engine, q.copy(), np.zeros(10), 0.0
        self.next_q, self.next_qd, self.residual = q.copy(), np.zeros(10), 0.0
        self.states: list[np.ndarray] = []  # what set_state was given

    def set_state(self, q, qd):
        self.q, self.qd = np.array(q, float), np.array(qd, float)
        self.states.append(self.q)

    def set_scheme(self, actuated):
        pass

    def step(self, tau, dt):
        self.q, self.qd = self.next_q.copy(), self.next_qd.copy()
        return PlantStep(self.q, self.qd, np.asarray(tau, float), self.residual)

    def step_free(self, dt, damping, max_substep):
        return self.step(-damping * self.next_qd, dt)


class FlatChain:
    """A closure that holds wherever the joints are (the stops' projection is the identity)."""

    def residual(self, q):
        return 0.0

    def project(self, q, free, tol, max_iterations):
        return q

    def constraint_jacobian_at_current(self):
        return np.zeros((6, 10))  # no constraint: the rates stay as they are


def stepper(config, engine: str = "exact") -> tuple[Stepper, ScriptedPlant]:
    q = 0.5 * (config.lower_mdh + config.upper_mdh)
    plant = ScriptedPlant(engine, q)
    return Stepper(plant, FlatChain(), config, RATE, q.copy()), plant


def step(s: Stepper, tau=None, joint_stops=True):
    return s.step(tau, 0.05, 0.001, 20.0, joint_stops)


def test_a_step_under_a_command_reports_its_torque_and_counts_time(config):
    s, plant = stepper(config)
    plant.next_qd = np.full(10, 0.1)
    report = step(s, np.full(10, 0.3))
    assert report.verdict == "ok" and report.lines == ()
    assert np.all(s.last_effort == 0.3) and np.all(s.qd == 0.1)
    assert s.step_count == 1 and s.t == pytest.approx(0.01)
    report = step(s)  # no command: the damping alone
    assert np.allclose(s.last_effort, -0.05 * 0.1) and s.t == 0.02


@pytest.mark.parametrize(
    "name, residual, speed, verdict, lines",
    [
        ("a clean step", 0.0, 0.1, "ok", []),
        ("a step with a closure residual worth a warning", 1e-8, 0.1, "closure_warning", [(True, "closure")]),
        ("a step that lost the closure", 1e-3, 0.1, "failed", [(True, "integration")]),
        ("a runaway joint", 0.0, 50.0, "failed", [(True, "integration")]),
    ],
)
def test_the_verdicts_and_their_lines(config, name, residual, speed, verdict, lines):
    s, plant = stepper(config)
    before = s.q.copy()
    plant.residual, plant.next_qd = residual, np.full(10, speed)
    plant.next_q = before + 0.01
    report = step(s, np.zeros(10))
    assert report.verdict == verdict and [line[:2] for line in report.lines] == lines
    if verdict == "failed":  # held where it was, at rest
        assert np.array_equal(s.q, before) and np.all(s.qd == 0.0)
    else:
        assert np.allclose(s.q, before + 0.01)


def test_a_closure_warning_names_the_residual_and_the_engine(config):
    s, plant = stepper(config)
    plant.residual = 2e-8
    assert step(s).lines == ((True, "closure", "closure residual 2.00e-08 after the step (exact)"),)


def test_the_joint_stops_hold_a_joint_and_report_onset_and_clear(config):
    s, plant = stepper(config)
    inside = plant.q.copy()
    plant.next_q = inside.copy()
    plant.next_q[1] = config.upper_mdh[1] + 0.1
    plant.next_qd = np.full(10, 0.2)
    report = step(s)
    name = config.joint_names[1]
    assert report.lines == ((True, "joint_stop", f"{name} at the end of NAO's range: held at the stop"),)
    assert s.q[1] == config.upper_mdh[1] and s.qd[1] == 0.0 and s.qd[0] == 0.2  # only the motion into it
    assert np.array_equal(plant.states[-1], s.q)  # the plant put on the stop too
    assert step(s).lines == ()  # still there: nothing new to say
    plant.next_q = inside
    assert step(s).lines == ((False, "joint_stop_clear", "every joint within its range again"),)


@pytest.mark.parametrize("engine, joint_stops", [("exact", False), ("mujoco", True)])
def test_no_stops_when_off_or_on_mujoco_which_has_limits_of_its_own(config, engine, joint_stops):
    s, plant = stepper(config, engine)
    plant.next_q = plant.q.copy()
    plant.next_q[1] = config.upper_mdh[1] + 0.1
    assert step(s, joint_stops=joint_stops).lines == ()
    assert s.q[1] == config.upper_mdh[1] + 0.1


@given(st.lists(st.floats(-100.0, 100.0), min_size=10, max_size=10))
def test_motor_torque_is_on_the_actuated_joints_only_and_within_the_peak(config, effort):
    s, _ = stepper(config)
    tau = s.motor_torque(np.asarray(effort), ACTUATED)
    passive = np.setdiff1d(np.arange(10), ACTUATED)
    assert np.all(tau[passive] == 0.0) and np.all(np.abs(tau) <= config.peak_torque)
    inside = np.abs(config.rate_from_nao(np.asarray(effort))) <= config.peak_torque
    assert np.allclose(
        tau[ACTUATED][inside[ACTUATED]], config.rate_from_nao(np.asarray(effort))[ACTUATED][inside[ACTUATED]]
    )


def driver_values(**changes) -> SimpleNamespace:
    """The driver's parameters as the schema gives them (nodes/sim_driver.yaml), a few of them changed."""
    config, _ = load_suite()
    q = random_grasp(config.lower_mdh, config.upper_mdh, np.random.default_rng(3))
    values = dict(
        grasp_nao=list(config.to_nao(q)),
        object_mass=0.1,
        object_sides=[0.1, 0.05, 0.05],
        engine="exact",
        passive_viscous_friction=0.0,
        rate=RATE,
        plant_object_mass=0.0,
        plant_com_offset=[0.0, 0.0, 0.0],
        plant_link_mass_scale=1.0,
        push_time=-1.0,
        push_duration=0.1,
        push_wrench=[0.0] * 6,
    )
    return SimpleNamespace(**(values | changes))


def test_the_plant_mismatch_from_the_parameters():
    nominal = plant_mismatch(driver_values())
    assert nominal.object_mass is None and nominal.push is None and nominal.link_mass_scale == 1.0
    pushed = plant_mismatch(driver_values(plant_object_mass=0.3, push_time=1.0, push_wrench=[1.0] + [0.0] * 5))
    assert pushed.object_mass == 0.3 and pushed.push.active(1.05) and not pushed.push.active(1.2)


def test_the_suite_stepper_steps_the_exact_engine_at_rest():
    values = driver_values()
    config, _ = load_suite()
    s = suite_stepper(config, values, ACTUATED)
    assert np.allclose(config.to_nao(s.q), values.grasp_nao) and s.plant.engine == "exact" and s.rate == RATE
    report = step(s, np.zeros(10), joint_stops=False)
    assert report.verdict in ("ok", "closure_warning") and s.step_count == 1
    assert report.residual < EXACT_CLOSURE_FAIL
