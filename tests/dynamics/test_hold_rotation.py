"""The scheme manager's thermal rotation (runtime/hold_rotation.py): a hold's candidates and their heat,
the switch asked for at a report (STRICT to rotate, BEST_EFFORT for relief), a refusal leaving
the candidate out, the hold ending when the reference moves; over a 10-minute hold where the
fixed scheme overheats, every motor stays below its limit."""

from __future__ import annotations

import dataclasses
import pathlib

import numpy as np
import pytest
import yaml

from nao_coop_dynamics.control.switching import BEST_EFFORT, STRICT
from nao_coop_dynamics.control.thermal_rotation import Reason, RotationSettings
from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.motor_heat import heat_coefficients
from nao_coop_dynamics.model.suite import grasped_suite_model, load_suite
from nao_coop_dynamics.model.thermal import ThermalState, advance
from nao_coop_dynamics.model.thermal_config import load_thermal_config
from nao_coop_dynamics.runtime.hold_rotation import HoldRotation, hold_heat
from nao_coop_kinematics.actuation import parse_joint_set
from nao_coop_kinematics.analysis.census import admissibility
from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.runtime.admissible_schemes import AdmissibleSchemes

CONFIG, TABLE = load_suite()
GRASP = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]  # config/suite.yaml
SCHEMA = (
    pathlib.Path(__file__).resolve().parents[2]
    / "ros2_ws/src/nao_coop_dynamics/nao_coop_dynamics/nodes/scheme_manager.yaml"
)
MODEL, Q = grasped_suite_model(CONFIG, GRASP, 0.2, [0.1, 0.05, 0.05])
DYNAMICS = ClosedLoopDynamics(MODEL)
CENSUS = AdmissibleSchemes(admissibility(build_model(CONFIG), CONFIG.lower_mdh, CONFIG.upper_mdh))
THERMAL = load_thermal_config().joint_model()
HEAT = heat_coefficients(CONFIG.motors)
PEAK = CONFIG.peak_torque
FOUR = TABLE.parse("4")  # 11100-00100: RShoulderPitch at 3.8 W, overheats in 160 s at the grasp
SETTINGS = RotationSettings(margin=5.0, hysteresis=5.0, min_dwell=10.0)


def rotation() -> HoldRotation:
    return HoldRotation(THERMAL, HEAT, DYNAMICS)


def hot(joint: int, temperature: float) -> np.ndarray:
    out = THERMAL.t_ambient.copy()
    out[joint] = temperature
    return out


def look(r: HoldRotation, t: float, temperature, active=FOUR, held=Q, schemes=None):
    return r.look(t, temperature, active, CENSUS.cooperative if schemes is None else schemes, held, PEAK, SETTINGS)


def test_the_candidates_hold_still_within_the_peaks_and_a_passive_joint_heats_nothing():
    kept, heat = hold_heat(DYNAMICS, Q, CENSUS.cooperative, HEAT, PEAK)
    assert FOUR in kept and heat.shape == (len(kept), 10) and 2 < len(kept) <= len(CENSUS.cooperative)
    for scheme, power in zip(kept, heat):
        passive = [j for j in range(10) if j not in scheme.actuated]
        assert np.all(power[passive] == 0.0) and np.all(power >= 0.0)
    assert heat[kept.index(FOUR)].argmax() == 0  # RShoulderPitch


# (reports as (t, temperature)) -> the request at the last one (None: none)
CASES = [
    ("a first report measures nothing yet", [(0.0, hot(0, 25.0))], None),
    ("cold: held", [(0.0, hot(0, 25.0)), (1.0, hot(0, 25.0))], None),
    ("due: rotated STRICT", [(0.0, hot(0, 75.0)), (1.0, hot(0, 79.8))], (STRICT, Reason.ROTATE)),
    ("at the limit: relieved BEST_EFFORT", [(0.0, hot(0, 85.0)), (1.0, hot(0, 85.0))], (BEST_EFFORT, Reason.LIMIT)),
]


@pytest.mark.parametrize("what, reports, expected", CASES, ids=[c[0] for c in CASES])
def test_event_outcome(what, reports, expected):
    r = rotation()
    for t, temperature in reports:
        request = look(r, t, temperature).request
    if expected is None:
        assert request is None
        return
    assert (request.strictness, request.reason) == expected
    assert request.scheme != FOUR and request.scheme in CENSUS.cooperative
    kept, heat = hold_heat(DYNAMICS, Q, [FOUR, request.scheme], HEAT, PEAK)
    assert heat[1][0] < heat[0][0]  # it heats the hot motor less


def test_an_answer_moves_the_rotation_on_and_a_refusal_leaves_the_candidate_out():
    r = rotation()
    look(r, 0.0, hot(0, 75.0))
    first = look(r, 1.0, hot(0, 79.8)).request
    assert look(r, 2.0, hot(0, 80.0)).request is None  # one request at a time
    r.answered(False)
    second = look(r, 3.0, hot(0, 80.0)).request
    assert second is not None and second.scheme != first.scheme and first.scheme in r.left_out
    r.answered(True)
    assert r.candidates[r.state.scheme] == second.scheme
    assert look(r, 4.0, hot(0, 79.0), active=second.scheme).request is None  # in force, cool: held


def test_the_hold_ends_when_the_reference_moves():
    r = rotation()
    look(r, 0.0, hot(0, 75.0))
    look(r, 1.0, hot(0, 79.8))
    r.answered(False)
    assert r.left_out and r.holding is False  # rebuilt at the next look
    look(r, 2.0, hot(0, 79.8))
    assert r.holding
    assert look(r, 3.0, hot(0, 79.8), held=None).request is None
    assert not r.holding and not r.left_out


def test_a_scheme_that_is_no_candidate_sits_the_hold_out_said_once():
    redundant = parse_joint_set(TABLE, "11110-00100", CONFIG.joint_names)
    r = rotation()
    look(r, 0.0, hot(0, 84.0), active=redundant)
    first = look(r, 1.0, hot(0, 84.0), active=redundant)
    assert first.request is None and "nothing to rotate" in first.line
    assert look(r, 2.0, hot(0, 84.0), active=redundant) == (None, None)


def test_a_hot_report_counts_when_hotter_than_the_estimate():
    r = rotation()
    cold = THERMAL.t_ambient
    r.look(0.0, cold, FOUR, CENSUS.cooperative, Q, PEAK, SETTINGS, {0: 85.0})
    assert r.look(1.0, cold, FOUR, CENSUS.cooperative, Q, PEAK, SETTINGS, {0: 85.0}).request is not None


def test_a_ten_minute_hold_where_the_fixed_scheme_overheats_stays_below_every_limit():
    r, state, active, period = rotation(), ThermalState(0.0, THERMAL.t_ambient), FOUR, 1.0
    kept, heat = hold_heat(DYNAMICS, Q, CENSUS.cooperative, HEAT, PEAK)
    power = dict(zip(kept, heat))
    peak, switches = THERMAL.t_ambient.copy(), 0
    for k in range(600):
        request = look(r, k * period, state.temperature, active).request
        if request is not None:
            r.answered(True)
            active, switches = request.scheme, switches + 1
        state = advance(THERMAL, state, power[active], (k + 1) * period)
        peak = np.maximum(peak, state.temperature)
    fixed = advance(THERMAL, ThermalState(0.0, THERMAL.t_ambient), power[FOUR], 600.0)
    assert fixed.temperature.max() > THERMAL.t_max.max()  # alone, no. 4 overheats
    assert switches >= 1 and np.all(peak < THERMAL.t_max)


def test_the_manager_s_defaults_are_the_hold_study_s():
    schema = yaml.safe_load(SCHEMA.read_text())["scheme_manager"]
    defaults = dataclasses.asdict(RotationSettings())
    names = {"margin": "thermal_margin", "hysteresis": "thermal_hysteresis", "min_dwell": "thermal_dwell"}
    assert {k: schema[v]["default_value"] for k, v in names.items()} == {k: defaults[k] for k in names}
