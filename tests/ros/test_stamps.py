"""builtin_interfaces Time and Duration <-> seconds (ros/stamps.py): rounded to the nanosecond."""

from __future__ import annotations

import pytest
from builtin_interfaces.msg import Duration, Time
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.ros.stamps import stamp_seconds, to_duration, to_stamp

# up to a day: the suite's stamps (simulated time from 0, or the wall clock's seconds)
SECONDS = st.floats(min_value=0.0, max_value=86_400.0, allow_nan=False)


@settings(deadline=None)
@given(SECONDS)
def test_a_stamp_is_the_seconds_to_the_nanosecond(seconds):
    stamp = to_stamp(seconds)
    assert isinstance(stamp, Time) and 0 <= stamp.nanosec < 1_000_000_000
    assert stamp.sec * 1_000_000_000 + stamp.nanosec == round(seconds * 1e9)
    assert abs(stamp_seconds(stamp) - seconds) <= 0.5e-9 + 1e-15 * seconds


@settings(deadline=None)
@given(st.floats(min_value=-86_400.0, max_value=86_400.0, allow_nan=False))
def test_a_duration_is_the_seconds_to_the_nanosecond_either_sign(seconds):
    duration = to_duration(seconds)
    assert isinstance(duration, Duration) and 0 <= duration.nanosec < 1_000_000_000
    assert duration.sec * 1_000_000_000 + duration.nanosec == round(seconds * 1e9)
    assert stamp_seconds(duration) == pytest.approx(seconds, abs=1e-9)


# up to ~12 days (simulated time): there a float64 of seconds still resolves a quarter nanosecond
# (a wall-clock stamp, ~1.7e9 s, comes back within a few hundred ns only)
@settings(deadline=None)
@given(st.integers(min_value=0, max_value=2**20), st.integers(min_value=0, max_value=999_999_999))
def test_a_stamp_read_and_written_again_is_the_same_stamp(sec, nanosec):
    assert to_stamp(stamp_seconds(Time(sec=sec, nanosec=nanosec))) == Time(sec=sec, nanosec=nanosec)


@pytest.mark.parametrize(
    "seconds, sec, nanosec",
    [(0.0, 0, 0), (1.5, 1, 500_000_000), (2.25e-9, 0, 2), (0.9999999999, 1, 0), (-0.25, -1, 750_000_000)],
)
def test_known_values_and_the_carry_into_seconds(seconds, sec, nanosec):
    assert (to_duration(seconds).sec, to_duration(seconds).nanosec) == (sec, nanosec)
    if seconds >= 0:
        assert (to_stamp(seconds).sec, to_stamp(seconds).nanosec) == (sec, nanosec)
