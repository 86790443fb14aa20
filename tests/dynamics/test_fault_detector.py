"""The motor-fault detector (runtime/fault_detector.py): the constrained residual, isolation by the
columns of N_A^T for any N and m, "k of n" persistence, ambiguity where columns are alike, and the
controller against the exact plant with a motor cut: found within a few cycles, the right joint,
no false alarm without a fault."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.control.control import computed_torque
from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.suite import grasped_suite_model, suite_dynamics, suite_object
from nao_coop_dynamics.runtime.fault_detector import (
    DetectorSettings,
    DetectorState,
    FaultDetector,
    Residual,
    Verdict,
    assess,
    constrained_residual,
    isolate,
)
from nao_coop_dynamics.sim.closed_loop import demo_timeline
from nao_coop_dynamics.sim.exact import exact_plant
from nao_coop_dynamics.sim.faults import motor_cut, motor_weak
from nao_coop_dynamics.sim.plant import PlantMismatch
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.schemes import parse_mask

from .strategies import ADMISSIBLE, grasped_model, regular_state, seeds

GRASP_NAO = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]  # config/suite.yaml
SIDES = [0.1, 0.05, 0.05]
SCHEME = parse_mask("11100-00100")  # Table 2 no. 4, the demo's first
DT = 0.01
CUT_AT = 0.3
SETTINGS = DetectorSettings()


def orthonormal(rng, n, m):
    return np.linalg.qr(rng.normal(size=(n, m)))[0]


@given(seed=seeds, n=st.integers(4, 12), data=st.data())
def test_a_lost_motor_leaves_a_residual_along_its_column_for_any_n_and_m(seed, n, data):
    rng = np.random.default_rng(seed)
    m = data.draw(st.integers(1, n - 1))
    k = data.draw(st.integers(m, n))
    basis = orthonormal(rng, n, m)
    actuated = sorted(rng.choice(n, size=k, replace=False).tolist())
    tau = np.zeros(n)
    tau[actuated] = rng.normal(size=k)
    applied = tau.copy()
    lost = int(rng.choice(actuated))
    applied[lost] = 0.0
    # generalized forces the applied torques balance: N^T g = N_A^T tau_applied
    generalized = basis @ (basis[actuated].T @ applied[actuated]) + (np.eye(n) - basis @ basis.T) @ rng.normal(size=n)
    res = constrained_residual(basis, generalized, tau, actuated)
    assert res.r.shape == (m,) and res.columns.shape == (m, k)
    np.testing.assert_allclose(res.r, -basis[lost] * tau[lost], atol=1e-10)
    healthy = constrained_residual(basis, generalized, applied, actuated)
    np.testing.assert_allclose(healthy.r, 0.0, atol=1e-10)


@given(seed=seeds)
def test_isolation_names_the_lost_motor_when_the_columns_differ(seed):
    rng = np.random.default_rng(seed)
    basis = orthonormal(rng, 10, 4)
    actuated = (0, 1, 2, 7)
    columns = basis[list(actuated)].T
    cos = np.abs(columns.T @ columns) / np.outer(*(2 * [np.linalg.norm(columns, axis=0)]))
    lost = int(rng.choice(actuated))
    i = actuated.index(lost)
    residuals = [Residual(-columns[:, i] * rng.uniform(0.5, 2.0), columns, actuated) for _ in range(3)]
    verdict, candidates, fractions = isolate(residuals, SETTINGS)
    # a residual along c_i is explained by joint j in the fraction cos^2(c_i, c_j)
    alike = {
        actuated[j]
        for j in range(4)
        if j != i and (cos[i, j] ** 2 >= 1 - SETTINGS.isolation_margin or cos[i, j] >= SETTINGS.parallel_cos)
    }
    if not alike:
        assert verdict == Verdict.ISOLATED and candidates == [lost]
    else:
        assert verdict == Verdict.AMBIGUOUS and set(candidates) == {lost} | alike  # never a wrong joint alone
    assert fractions[0] == pytest.approx(1.0)


def test_nearly_parallel_columns_are_ambiguous_with_both_candidates_not_a_guess():
    base = np.array([1.0, 0.0])
    near = np.array([np.cos(0.01), np.sin(0.01)])  # 0.6 degrees apart: a scheme near its singularity
    columns = np.column_stack([base, near, [0.0, 1.0]])
    residuals = [Residual(-near * 0.8, columns, (3, 5, 6))] * 3
    verdict, candidates, _ = isolate(residuals, SETTINGS)
    assert verdict == Verdict.AMBIGUOUS and set(candidates) == {3, 5}
    far = np.column_stack([base, [np.cos(0.5), np.sin(0.5)], [0.0, 1.0]])
    verdict, candidates, _ = isolate([Residual(-far[:, 1] * 0.8, far, (3, 5, 6))] * 3, SETTINGS)
    assert verdict == Verdict.ISOLATED and candidates == [5]


def test_a_residual_no_single_motor_explains_is_said_so():
    columns = np.eye(3)
    verdict, candidates, fractions = isolate([Residual(np.array([1.0, 1.0, 1.0]), columns, (0, 1, 2))], SETTINGS)
    assert verdict == Verdict.UNEXPLAINED and max(fractions) == pytest.approx(1 / 3)


def test_a_motor_commanded_no_torque_is_never_the_one_found_missing_it():
    window, column = (), np.array([0.0, 1.0])
    tau = np.full(10, 1.0)
    tau[4] = 0.0  # the joint the residual points at was commanded nothing
    for _ in range(3):
        window, detection = assess(window, spike(column, 1.0), tau, SETTINGS)
    assert detection.verdict == Verdict.UNEXPLAINED and detection.joint is None and detection.alarm
    assert "no single motor explains (best: joint 4 100 %)" in detection.message


def spike(column, size):
    return Residual(-column * size, column[:, None], (4,))


# the norms of |r| cycle after cycle -> the verdict after the last (threshold 0.05, 3 of 5)
PERSISTENCE = [
    ([0.0, 0.0, 0.0, 0.0, 0.0], Verdict.OK),
    ([1.0, 0.0, 0.0, 0.0, 0.0], Verdict.OK),  # one noisy cycle
    ([1.0, 0.0, 1.0, 0.0, 0.0], Verdict.OK),
    ([1.0, 0.0, 1.0, 0.0, 1.0], Verdict.ISOLATED),  # 3 of the last 5
    ([1.0, 1.0, 1.0], Verdict.ISOLATED),
    ([1.0, 1.0, 1.0, 0.0, 0.0, 0.0], Verdict.OK),  # the first fell out of the window
    ([0.04, 0.04, 0.04, 0.04], Verdict.OK),  # under the threshold
]


@pytest.mark.parametrize("norms, expected", PERSISTENCE)
def test_the_alarm_needs_k_abnormal_cycles_of_the_last_n(norms, expected):
    window, column = (), np.array([0.0, 1.0])
    for size in norms:
        window, detection = assess(window, spike(column, size), np.full(10, 1.0), SETTINGS)
    assert detection.verdict == expected and len(window) <= SETTINGS.window
    if expected == Verdict.ISOLATED:
        assert detection.joint == 4 and detection.missing == pytest.approx(1.0)
        assert "joint 4 (cut" in detection.message


@pytest.mark.parametrize("args", [{"threshold": 0.0}, {"count": 6}, {"count": 0}, {"explained": 0.0}])
def test_bad_settings_are_refused(args):
    with pytest.raises(ValueError):
        DetectorSettings(**args)


@given(seed=seeds, index=st.integers(0, len(ADMISSIBLE) - 1))
def test_the_model_residual_vanishes_when_the_motors_apply_the_clidm_torques(config, model, seed, index):
    grasped, q, rng = grasped_model(config, model, seed)
    dynamics = ClosedLoopDynamics(grasped)
    scheme = parse_mask(ADMISSIBLE[index])
    state = regular_state(dynamics, q, scheme, rng)
    if state is None:
        return
    qd, qdd, result = state
    res = FaultDetector(grasped).residual(q, qd, qdd, result.tau, scheme.actuated)
    assert res.norm <= 1e-8 * max(1.0, float(np.abs(result.tau).max()))


@pytest.fixture(scope="module")
def loop(config):
    model, q = grasped_suite_model(config, GRASP_NAO, 0.2, SIDES)
    timeline = demo_timeline(config, ClosureKernel(model), SCHEME, q, [0.1] * 4, 0.5, 2, DT, 1e-3)
    grasped, q_grasp = suite_object(config, GRASP_NAO, 0.2, SIDES)
    dynamics = suite_dynamics(config, GRASP_NAO, 0.2, SIDES, armature_modelled=True)
    return timeline, grasped, q_grasp, dynamics


def run(config, loop, faults, duration):
    """The controller against the exact plant, the detector fed each cycle: the detections."""
    timeline, grasped, q_grasp, dynamics = loop
    plant = exact_plant(config, q_grasp, grasped, SCHEME.actuated, PlantMismatch(faults=faults))
    detector, state, detections = FaultDetector(dynamics.model, dynamics.friction), DetectorState(), []
    for k in range(int(round(duration / DT))):
        t = k * DT
        q, qd = plant.q, plant.qd
        out = computed_torque(dynamics, SCHEME, q, qd, *timeline.sample(t), 400.0, 40.0, config.peak_torque)
        state, detection = detector.update(state, t, q, qd, out.tau, SCHEME.actuated)
        detections.append((t, detection))
        plant.step(out.tau, DT)
    return detections


def test_no_false_alarm_over_a_fault_free_run(config, loop):
    detections = run(config, loop, (), 1.0)  # the whole demo: out and back
    assert all(d.verdict == Verdict.OK for _, d in detections)
    assert max(d.residual for _, d in detections[1:]) < SETTINGS.threshold / 100  # far under it


@pytest.mark.parametrize("joint", SCHEME.actuated)
def test_a_motor_cut_is_found_within_a_few_cycles_and_the_joint_isolated(config, loop, joint):
    detections = run(config, loop, (motor_cut(joint, CUT_AT),), CUT_AT + 0.1)
    before = [d for t, d in detections if t < CUT_AT + 1e-9]
    assert all(d.verdict == Verdict.OK for d in before)
    alarms = [(t, d) for t, d in detections if d.alarm]
    assert alarms, f"joint {joint}'s cut not found"
    t, first = alarms[0]
    assert t - CUT_AT <= 6 * DT  # the first faulty step's residual at CUT_AT + DT, then 3 of 5 (and a small command)
    assert first.verdict == Verdict.ISOLATED and first.joint == joint
    assert all(d.verdict == Verdict.ISOLATED and d.joint == joint for _, d in alarms)
    assert first.missing == pytest.approx(1.0, abs=1e-3)


def test_a_weak_motor_is_found_with_part_of_its_torque_missing(config, loop):
    detections = run(config, loop, (motor_weak(2, CUT_AT, 0.6),), CUT_AT + 0.1)  # commanded about 1 N m
    alarms = [d for _, d in detections if d.alarm]
    assert alarms and alarms[0].joint == 2 and 0.2 < alarms[0].missing < 0.8
    assert "joint 2 (weak" in alarms[0].message


def test_time_going_back_starts_again_without_an_alarm(config, loop):
    _, _, q_grasp, dynamics = loop
    detector = FaultDetector(dynamics.model)
    state, _ = detector.update(DetectorState(), 1.0, q_grasp, np.zeros(10), np.zeros(10), SCHEME.actuated)
    state, detection = detector.update(state, 0.0, q_grasp, np.zeros(10), np.zeros(10), SCHEME.actuated)
    assert detection.verdict == Verdict.OK and state.last.t == 0.0 and state.window == ()


def test_a_cycle_off_the_period_is_not_judged_and_clears_the_window(config, loop):
    """A state missed on a starved machine: the residual assumes one command over one period."""
    _, _, q_grasp, dynamics = loop
    detector = FaultDetector(dynamics.model, dynamics.friction, DetectorSettings(period=DT))
    tau, rest = np.full(10, 5.0), np.zeros(10)  # a large command, the arms at rest: an abnormal residual
    state, _ = detector.update(DetectorState(), 0.0, q_grasp, rest, tau, SCHEME.actuated)
    state, _ = detector.update(state, DT, q_grasp, rest, tau, SCHEME.actuated)
    assert state.window and state.window[-1] is not None  # judged: abnormal
    state, detection = detector.update(state, 3 * DT, q_grasp, rest, tau, SCHEME.actuated)
    assert detection.verdict == Verdict.OK and state.window == ()
