"""control/thermal_rotation.py: which scheme the automatic mode holds with, event by event, and a
10-minute hold where a fixed scheme overheats but the rotation keeps every motor below its limit."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.control.thermal_rotation import Reason, RotationSettings, RotationState, SchemeRotation
from nao_coop_dynamics.model.thermal import ThermalModel, advance, ambient_state, time_to_limit

# three motors alike: R 10 K/W, C 10 J/K (tau 100 s), 25 C ambient, 85 C limit; with the default
# settings a scheme is due at 80 C and may be entered below 75 C
MODEL = ThermalModel(r_th=[10.0] * 3, heat_capacity=[10.0] * 3, t_ambient=[25.0] * 3, t_max=[85.0] * 3)
HEAT = {  # W per motor, and the steady temperatures they give
    "A": [8.0, 0.0, 0.0],  # 105 C on motor 0: overheats
    "B": [0.0, 8.0, 0.0],  # 105 C on motor 1
    "C": [0.0, 0.0, 4.0],  # 65 C on motor 2
    "D": [3.0, 3.0, 0.0],  # 55 C on motors 0 and 1: the coolest
    "E": [7.0, 0.0, 0.0],  # 95 C on motor 0: overheats, more slowly than A
}


def rotation(names: str, **overrides) -> SchemeRotation:
    return SchemeRotation(MODEL, [HEAT[n] for n in names], RotationSettings(**overrides))


# (candidates, in use (name, since) or None for the start, now, temperatures, settings) ->
# (the scheme held, switched, reason)
CASES = [
    ("ABCDE", None, 0.0, [25, 25, 25], {}, ("D", False, Reason.START)),  # inf below 75 C: the coolest
    ("ABCDE", ("A", 0.0), 100.0, [50, 25, 25], {}, ("A", False, Reason.HOLD)),
    ("ABCDE", ("A", 0.0), 100.0, [79.5, 25, 25], {}, ("A", False, Reason.HOLD)),  # 80 C in 2 s
    ("ABCDE", ("A", 0.0), 100.0, [79.9, 25, 25], {}, ("D", True, Reason.ROTATE)),  # 80 C before the next look
    ("ABCDE", ("D", 0.0), 100.0, [82, 25, 25], {}, ("D", False, Reason.HOLD)),  # over 80 C but cooling
    ("ABCDE", ("A", 95.0), 100.0, [80, 25, 25], {}, ("A", False, Reason.DWELL)),  # limit in 22 s, dwell 5 s
    ("ABCDE", ("A", 95.0), 100.0, [84, 25, 25], {}, ("D", True, Reason.ROTATE)),  # limit in 4.9 s: go now
    ("ABCDE", ("A", 0.0), 100.0, [85, 25, 25], {}, ("D", True, Reason.LIMIT)),
    ("A", ("A", 0.0), 100.0, [85, 25, 25], {}, ("A", False, Reason.EXHAUSTED)),
    ("A", ("A", 0.0), 100.0, [80, 25, 25], {}, ("A", False, Reason.NO_COOLER)),
    ("AE", ("A", 0.0), 100.0, [80, 25, 25], {}, ("E", True, Reason.RELIEF)),  # limit in 40.5 s, not 22.3 s
    ("AE", ("A", 0.0), 100.0, [80, 25, 25], {"min_dwell": 30.0}, ("A", False, Reason.NO_COOLER)),
    ("AB", ("A", 0.0), 100.0, [80, 70, 25], {}, ("B", True, Reason.ROTATE)),  # B below 75 C for 15 s
    ("AB", ("A", 0.0), 100.0, [80, 74, 25], {}, ("B", True, Reason.RELIEF)),  # 75 C in 3.3 s: not entered
    ("AB", ("A", 0.0), 100.0, [80, 74, 25], {"hysteresis": 0.0, "min_dwell": 0.0}, ("B", True, Reason.ROTATE)),
    ("AB", ("A", 0.0), 100.0, [80, 79, 25], {}, ("A", False, Reason.NO_COOLER)),  # B's limit in 26 s < 22 + 10
]


@pytest.mark.parametrize("names, in_use, now, temperature, overrides, expected", CASES)
def test_event_outcome(names, in_use, now, temperature, overrides, expected):
    chooser = rotation(names, **overrides)
    if in_use is None:
        decision = chooser.start(now, np.array(temperature, float))
        since = now
    else:
        since = in_use[1]
        decision = chooser.decide(now, RotationState(names.index(in_use[0]), since), np.array(temperature, float))
    scheme, switched, reason = expected
    assert (names[decision.state.scheme], decision.switched, decision.reason) == (scheme, switched, reason)
    assert decision.state.since == (now if switched else since)


def test_due_in_is_the_closed_form_time_to_the_switch_level():
    decision = rotation("ABCDE").decide(100.0, RotationState(0, 0.0), np.array([50.0, 25.0, 25.0]))
    assert decision.due_in == pytest.approx(100.0 * math.log((105 - 50) / (105 - 80)))
    assert rotation("ABCDE").start(0.0, np.array([25.0] * 3)).due_in == math.inf


def test_bad_inputs_are_refused():
    chooser = rotation("AB")
    with pytest.raises(ValueError, match="no candidate 2"):
        chooser.decide(1.0, RotationState(2, 0.0), np.array([25.0] * 3))
    with pytest.raises(ValueError, match="time went back"):
        chooser.decide(1.0, RotationState(0, 2.0), np.array([25.0] * 3))
    with pytest.raises(ValueError, match="3 finite values"):
        chooser.decide(1.0, RotationState(0, 0.0), np.array([25.0, math.nan, 25.0]))
    with pytest.raises(ValueError, match="period must be positive"):
        RotationSettings(period=0.0)
    with pytest.raises(ValueError, match="margin"):
        RotationSettings(margin=-1.0)
    with pytest.raises(ValueError, match=">= 0 W"):
        SchemeRotation(MODEL, [[-1.0, 0.0, 0.0]])


def run_hold(chooser: SchemeRotation, start: int, horizon: float = 600.0):
    """The hold as the suite runs it: a decision every period, the exact model in between. Returns the
    switches and each motor's peak; fails the moment a motor would reach its limit."""
    model, period = chooser.model, chooser.settings.period
    state = ambient_state(model)
    decision = chooser.start(0.0, state.temperature, start)
    switches, peak = [], state.temperature.copy()
    for k in range(math.ceil(horizon / period)):
        t = k * period
        decision = chooser.decide(t, decision.state, state.temperature)
        switches += [(t, decision.reason)] if decision.switched else []
        heat = chooser.power[decision.state.scheme]
        end = min(horizon, t + period)
        assert time_to_limit(model, state.temperature, heat).min() > end - t, f"a limit reached after {t} s"
        state = advance(model, state, heat, end)
        peak = np.maximum(peak, state.temperature)
    return switches, peak


@st.composite
def overheating_hold(draw):
    """Motors of random parameters; a scheme that overheats within 10 minutes, one that holds below the
    entry level (a haven), and random others, in random order."""
    n = draw(st.integers(2, 10))
    floats = lambda low, high: st.floats(low, high, allow_nan=False)  # noqa: E731
    ambient = np.array([draw(floats(15.0, 40.0)) for _ in range(n)])
    r_th = np.array([draw(floats(5.0, 80.0)) for _ in range(n)])
    tau = np.array([draw(floats(60.0, 600.0)) for _ in range(n)])
    t_max = ambient + np.array([draw(floats(30.0, 100.0)) for _ in range(n)])
    model = ThermalModel(r_th=r_th, heat_capacity=tau / r_th, t_ambient=ambient, t_max=t_max)
    rule = RotationSettings(
        margin=draw(floats(2.0, 10.0)),
        hysteresis=draw(floats(0.0, 10.0)),
        min_dwell=draw(floats(0.0, 30.0)),
        period=draw(st.sampled_from([1.0, 2.0])),
    )
    enter = t_max - rule.margin - rule.hysteresis
    heated = draw(st.lists(st.booleans(), min_size=n, max_size=n).filter(any))
    hot = np.where(heated, (t_max + [draw(floats(5.0, 300.0)) for _ in range(n)] - ambient) / r_th, 0.0)
    haven = np.array([draw(floats(0.0, 0.95)) for _ in range(n)]) * np.maximum(enter - ambient, 0.0) / r_th
    ceiling = (t_max + 300.0 - ambient) / r_th
    others = [np.array([draw(floats(0.0, 1.0)) for _ in range(n)]) * ceiling for _ in range(draw(st.integers(0, 5)))]
    candidates = [hot, haven, *others]
    order = draw(st.permutations(range(len(candidates))))
    return model, rule, np.array([candidates[i] for i in order]), order.index(0)


@settings(max_examples=40, deadline=None)
@given(case=overheating_hold())
def test_a_ten_minute_hold_where_a_fixed_scheme_overheats_stays_below_every_limit(case):
    model, rule, power, hot = case
    alone = time_to_limit(model, model.t_ambient, power[hot]).min()
    assume(alone < 600.0)  # the fixed scheme does overheat within the hold
    assume(np.all(model.t_max - rule.margin - rule.hysteresis > model.t_ambient))
    switches, peak = run_hold(SchemeRotation(model, power, rule), hot)
    assert np.all(peak < model.t_max)
    # it leaves the hot scheme once, for a scheme that never comes due: no chattering
    assert len(switches) == 1 and switches[0][0] <= alone, switches
