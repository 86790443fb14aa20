"""The steady controller status written into its CDR bytes (ros/controller_status_cdr.py): what
rclpy deserializes into the same message at every call on the reused buffer, and every other
shape of status told apart (published the normal way)."""

from __future__ import annotations

import math

from builtin_interfaces.msg import Time
from hypothesis import given, settings
from hypothesis import strategies as st
from rclpy.serialization import deserialize_message

from nao_coop_dynamics.ros.controller_status_cdr import NAN6, SteadyStatusWriter
from nao_coop_msgs.msg import ControllerStatus

WRITER = SteadyStatusWriter("not_used")
stamps = st.builds(Time, sec=st.integers(-(2**31), 2**31 - 1), nanosec=st.integers(0, 2**32 - 1))
doubles = st.floats(allow_nan=False)


def steady(stamp, sequence, eta, error) -> ControllerStatus:
    status = ControllerStatus(stamp=stamp, scheme_sequence=sequence, eta=eta, tracking_error=error)
    status.qp_status = "not_used"
    status.internal_wrench = status.internal_wrench_target = status.internal_wrench_missing = NAN6
    return status


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(stamps, st.integers(0, 2**32 - 1), doubles, doubles), min_size=1, max_size=3))
def test_the_writer_gives_the_steady_message(cycles):
    for cycle in cycles:
        status = steady(*cycle)
        assert WRITER.steady(status)
        read = deserialize_message(WRITER.write(status), ControllerStatus)
        for name in ControllerStatus.get_fields_and_field_types():
            if name.startswith("internal_wrench"):
                assert all(math.isnan(v) for v in getattr(read, name))
            else:
                assert getattr(read, name) == getattr(status, name), name


@given(
    st.sampled_from(
        [
            ("saturated", True),
            ("saturated_joints", ["RElbowRoll"]),
            ("stale_input", True),
            ("message", "singular configuration"),
            ("qp_status", "solved"),
            ("qp_status", ""),
        ]
    )
)
def test_any_other_status_is_not_steady(change):
    status = steady(Time(sec=1), 0, 0.0, 0.0)
    setattr(status, *change)
    assert not WRITER.steady(status)
