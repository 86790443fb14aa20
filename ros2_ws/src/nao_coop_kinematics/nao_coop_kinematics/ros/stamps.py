"""builtin_interfaces/Time <-> seconds."""

from __future__ import annotations

from builtin_interfaces.msg import Duration, Time


def stamp_seconds(stamp: Time | Duration) -> float:
    """A stamp (or a duration) in seconds."""
    return stamp.sec + stamp.nanosec * 1e-9


def to_stamp(seconds: float) -> Time:
    """Seconds as a stamp, rounded to the nanosecond."""
    sec, nanosec = divmod(int(round(seconds * 1e9)), 1_000_000_000)
    return Time(sec=sec, nanosec=nanosec)


def to_duration(seconds: float) -> Duration:
    """Seconds as a duration, rounded to the nanosecond."""
    sec, nanosec = divmod(int(round(seconds * 1e9)), 1_000_000_000)
    return Duration(sec=sec, nanosec=nanosec)
