"""Judging a real-time run on a shared machine.

In real time the loop tracks within its bound only while the machine lets it keep its period.
When it could not, the suite says so itself (a late step, a stale input dropped and named in a
log): the tracking bound is then not the machine's to meet, and the run is reported instead of
failed. Tracking itself is held to its bound in lock-step, where load cannot reach it.
"""

from __future__ import annotations

import re
import warnings
from collections.abc import Iterable, Sequence

import numpy as np

# the lines the suite logs when an input came too late to be used
OVERLOAD_TAGS = ("[joint_states/stale]", "[stale_input]")
LOGGED_AT = re.compile(r"^\[\w+\] \[(\d+\.\d+)\]")  # rclpy's "[WARN] [1797904172.431655191] [node]: ..."


def seconds(stamp) -> float:
    """A ROS stamp in seconds."""
    return stamp.sec + stamp.nanosec * 1e-9


class RealTimeShortfall(UserWarning):
    """A real-time run whose tracking could not be judged: the machine did not keep its period."""


def late_steps(stamps: Sequence[float], period: float, slack: float = 2.0) -> list[str]:
    """The steps that came more than ``slack`` periods after the one before.

    Args:
        stamps: the states' stamps in order [s].
        period: the loop's period [s].
        slack: how many periods a gap may last.

    Returns:
        One description per late step, empty when the loop kept its period.
    """
    gaps = np.diff(np.asarray(stamps, dtype=float))
    return [
        f"a step {gap * 1e3:.0f} ms after the one before (period {period * 1e3:.0f} ms)"
        for gap in gaps
        if gap > slack * period
    ]


def overload_lines(logs: Iterable[str], since: float | None = None) -> list[str]:
    """The log lines naming an input that came too late.

    Args:
        logs: the processes' logs.
        since: only the lines logged at or after this time [s, the nodes' clock] (an outage
            under test logs stale inputs by design before it); None: every line.
    """
    lines = [line for log in logs for line in log.splitlines() if any(tag in line for tag in OVERLOAD_TAGS)]
    if since is None:
        return lines
    return [line for line in lines if (at := LOGGED_AT.match(line)) is not None and float(at[1]) >= since]


def assert_tracked(rms: float, bound: float, shortfalls: Sequence[str], what: str = "rms") -> None:
    """The rms tracking error is within ``bound``, or the run measured why it could not be.

    Args:
        rms: the run's rms tracking error [rad] (or another figure of it, named by ``what``).
        bound: the bound a loop that keeps its period meets [rad].
        shortfalls: what the run itself measured or logged as falling behind real time.
        what: the figure's name in the messages.
    """
    assert_kept(rms < bound, f"tracking {what} {rms * 1e3:.1f} mrad >= {bound * 1e3:.1f} mrad", shortfalls)


def assert_kept(ok: bool, miss: str, shortfalls: Sequence[str]) -> None:
    """``ok``, or the run measured why a loop on a loaded machine could not make it.

    Args:
        ok: what a loop that keeps its period does (tracks within a bound, has a switch accepted).
        miss: what happened instead, for the messages.
        shortfalls: what the run itself measured or logged as falling behind real time.
    """
    if ok:
        return
    assert shortfalls, f"{miss} with the loop on time"
    warnings.warn(
        RealTimeShortfall(
            f"{miss}: not judged, the machine did not keep real time "
            f"({len(shortfalls)} signs, the first: {shortfalls[0]})"
        ),
        stacklevel=2,
    )


def summary_shortfalls(run: dict, rate_hz: float) -> list[str]:
    """What a demo's summary (``summary.json``'s ``run``) measured as falling behind real time."""
    signs = []
    if run["stale_cycles"]:
        signs.append(f"{run['stale_cycles']} cycles on a stale input")
    if run["on_time_share"] < 0.99:
        signs.append(f"{run['on_time_share']:.1%} of the commands on time")
    if run["loop_rate_hz"] < 0.97 * rate_hz:
        signs.append(f"the loop at {run['loop_rate_hz']:.1f} Hz for {rate_hz:.0f} Hz")
    return signs
