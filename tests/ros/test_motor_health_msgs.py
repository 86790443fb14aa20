"""ros/motor_health_msgs.py: a report's message and its fields back are the same report (the
stamp to the nanosecond); /diagnostics' temperatures are taken from the named status only, and
only when every joint's is there and finite."""

from __future__ import annotations

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.ros.motor_health_msgs import diagnostics_temperatures, health_fields, health_message
from nao_coop_dynamics.runtime.fault_response import HealthReport
from nao_coop_dynamics.runtime.motor_temperatures import Level, thermal_status


@settings(max_examples=60, deadline=None)
@given(
    stamp=st.integers(0, 10**12).map(lambda ns: ns * 1e-9),
    entries=st.lists(
        st.tuples(st.sampled_from(["RElbowYaw", "LWristYaw", "RShoulderPitch"]), st.integers(0, 3), st.floats(0, 5)),
        max_size=3,
    ),
)
def test_a_report_round_trips_through_its_message(stamp, entries):
    names, states, peaks = (tuple(e[i] for e in entries) for i in range(3))
    report = HealthReport(stamp, "detector", names, states, peaks)
    t, source, name, state, peak, temperature = health_fields(health_message(report))
    assert abs(t - stamp) < 1e-9 and source == "detector"
    assert (tuple(name), tuple(state), tuple(peak)) == (names, states, peaks) and len(temperature) == 0


def diagnostics(config, *statuses) -> DiagnosticArray:
    return DiagnosticArray(status=list(statuses))


def status(name: str, values) -> DiagnosticStatus:
    return DiagnosticStatus(name=name, values=[KeyValue(key=k, value=v) for k, v in values])


def test_the_controllers_temperatures_and_only_theirs(config):
    names = config.joint_names
    warm = np.linspace(30.0, 60.0, len(names))
    ours = thermal_status(names, warm, np.full(len(names), 80.0), 5.0)
    assert ours.level == Level.OK
    other = thermal_status(names, warm + 10.0, np.full(len(names), 80.0), 5.0)
    msg = diagnostics(config, status("/sim_driver", other.values), status("/controller", ours.values))
    (found,) = diagnostics_temperatures(msg, "/controller", names)
    np.testing.assert_allclose(found, warm, atol=0.005)  # written to 0.01 K
    assert diagnostics_temperatures(msg, "/elsewhere/controller", names) == []


def test_a_status_missing_a_joint_or_not_a_number_is_skipped(config):
    names = config.joint_names
    values = list(thermal_status(names, np.full(len(names), 40.0), np.full(len(names), 80.0), 5.0).values)
    missing = status("/controller", values[1:])
    nan = status("/controller", [(values[0][0], "nan")] + values[1:])
    text = status("/controller", [(values[0][0], "warm")] + values[1:])
    assert diagnostics_temperatures(diagnostics(config, missing, nan, text), "/controller", names) == []
