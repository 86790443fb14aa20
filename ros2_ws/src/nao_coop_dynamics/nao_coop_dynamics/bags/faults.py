"""What became of each motor fault injected into a recorded run: detected, switched, recovered.

The demo injects faults into the plant (``nao-coop demo --motor-fault JOINT:T``); the bag holds
what the suite did about them: the detector's reports on ``motor_health``, the schemes the
driver applied (``sim_driver/applied_scheme``) and the tracking error (``controller/status``).
For each fault, at ``t`` [s from the first joint_states: the plant's clock in lock-step, a few steps
ahead of it at most in real time, where the driver offers its state while its subscribers connect]:

- ``detected_after_s``: until the first report from the detector naming the joint FAILED or
  WEAK, at ``t`` or later (None: never);
- ``switched_to``, ``switched_after_s``: the first scheme applied at ``t`` or later that leaves
  the joint passive, its mask and when (None: none, or the joint was passive at ``t``);
- ``recovered_after_s``: until the tracking error is back under the recovery threshold and
  stays there for :data:`RECOVERY_HOLD_S` (None: never within the run; 0 when it never left);
  the threshold is the larger of :data:`RECOVERY_FLOOR` and :data:`RECOVERY_FACTOR` times the
  error's rms before the first fault, the run's normal tracking (MuJoCo's friction leaves some
  20 mrad, the exact engine about 1 mrad);
- ``fatal``: no admissible scheme avoids every joint lost by ``t`` (the census): the suite can
  only hold what it can.

:func:`fault_outcomes` is pure, on plain series; :func:`fault_summary` takes them from decoded
messages (:func:`.reader.read_messages`).
"""

from __future__ import annotations

import math
from collections.abc import Collection, Sequence
from dataclasses import asdict, dataclass

import numpy as np

from nao_coop_dynamics.bags.analysis import seconds, topic_key

RECOVERY_FLOOR = 5e-3  # rad: the lock-step tests' tracking bound (docs/nodes.md, "Tests")
RECOVERY_FACTOR = 2.0  # times the error's rms before the fault
RECOVERY_HOLD_S = 0.2  # the error stays under the threshold this long [s]
DETECTOR = "detector"  # MotorHealth.source of the controller's detector
# a stamp is a sum of steps: equal times may differ in the last bits
TIME_TOLERANCE = 1e-9
STAMP_DIGITS = 9  # the delays are given to the nanosecond, as stamps are


@dataclass(frozen=True)
class InjectedFault:
    """Joint ``joint``'s (NAO name) motor cut at ``t`` [s from the run's first state]."""

    joint: str
    t: float


@dataclass(frozen=True)
class HealthReport:
    """One MotorHealth message: when [s], who, and the joints it says are lost (FAILED or WEAK)."""

    t: float
    source: str
    lost: frozenset[str]


@dataclass(frozen=True)
class AppliedScheme:
    """A scheme the driver applied: when [s], its mask and its actuated joints (NAO names)."""

    t: float
    mask: str
    actuated: frozenset[str]


@dataclass(frozen=True)
class FaultOutcome:
    """What became of one fault (see the module); times in s after the fault."""

    joint: str
    t: float
    actuated: bool
    detected_after_s: float | None
    switched_to: str | None
    switched_after_s: float | None
    recovered_after_s: float | None
    recovery_threshold: float
    fatal: bool


def recovery_threshold(t: np.ndarray, error: np.ndarray, t_fault: float) -> float:
    """The tracking error [rad] under which a run counts as recovered from a fault at ``t_fault``.

    Args:
        t: the error's times [s].
        error: the tracking error [rad]; NaN where no torque was computed (stale input).
        t_fault: the fault's time [s].

    Returns:
        max(:data:`RECOVERY_FLOOR`, :data:`RECOVERY_FACTOR` x the rms of the finite errors before
        the fault); the floor when there are none.
    """
    before = error[(t < t_fault - TIME_TOLERANCE) & np.isfinite(error)]
    rms = float(np.sqrt(np.mean(before**2))) if before.size else 0.0
    return max(RECOVERY_FLOOR, RECOVERY_FACTOR * rms)


def recovered_after(
    t: np.ndarray, error: np.ndarray, t_fault: float, threshold: float, hold: float = RECOVERY_HOLD_S
) -> float | None:
    """How long after ``t_fault`` the error is under ``threshold`` to stay so for ``hold`` s.

    Args:
        t: the error's times [s], increasing.
        error: the tracking error [rad]; NaN (stale input) counts as above.
        t_fault: the fault's time [s].
        threshold: the recovery threshold [rad].
        hold: how long the error must stay under it [s].

    Returns:
        The time from the fault to the first sample of a run of samples under the threshold
        lasting ``hold`` within the recording; None when there is none.
    """
    start = None  # the first sample of the current run under the threshold
    for ti, ei in zip(t, error):
        if ti < t_fault - TIME_TOLERANCE:
            continue
        if not (math.isfinite(ei) and ei < threshold):
            start = None
            continue
        start = ti if start is None else start
        if ti - start >= hold - TIME_TOLERANCE:
            return max(0.0, float(start - t_fault))
    return None


def fault_outcomes(
    faults: Sequence[InjectedFault],
    reports: Sequence[HealthReport],
    applied: Sequence[AppliedScheme],
    t: np.ndarray,
    error: np.ndarray,
    admissible: Collection[frozenset[str]],
) -> list[FaultOutcome]:
    """What became of each fault (see the module), in the order given.

    Args:
        faults: the injected faults.
        reports: the MotorHealth reports, any source, any order.
        applied: the schemes the driver applied, any order (the first one in force from the start).
        t: the tracking error's times [s], increasing.
        error: the tracking error [rad] (NaN: stale input).
        admissible: the admissible schemes' actuated joints (NAO names).

    Returns:
        One :class:`FaultOutcome` per fault.
    """
    t, error = np.asarray(t, float), np.asarray(error, float)
    detections = sorted((r for r in reports if r.source == DETECTOR), key=lambda r: r.t)
    schemes = sorted(applied, key=lambda a: a.t)
    # the run's normal tracking: before any fault
    threshold = recovery_threshold(t, error, min((f.t for f in faults), default=math.inf))

    def delay(at: float | None, fault: InjectedFault) -> float | None:
        """From the fault to ``at`` [s], to the nanosecond."""
        return None if at is None else round(max(0.0, at - fault.t), STAMP_DIGITS)

    outcomes = []
    for fault in faults:
        since = fault.t - TIME_TOLERANCE
        detected = next((r.t for r in detections if r.t >= since and fault.joint in r.lost), None)
        in_force = [a for a in schemes if a.t <= fault.t + TIME_TOLERANCE]
        actuated = bool(in_force) and fault.joint in in_force[-1].actuated
        switch = (
            next((a for a in schemes if a.t >= since and fault.joint not in a.actuated), None) if actuated else None
        )
        lost = {f.joint for f in faults if f.t <= fault.t + TIME_TOLERANCE}
        recovered = recovered_after(t, error, fault.t, threshold)
        outcomes.append(
            FaultOutcome(
                joint=fault.joint,
                t=fault.t,
                actuated=actuated,
                detected_after_s=delay(detected, fault),
                switched_to=None if switch is None else switch.mask,
                switched_after_s=None if switch is None else delay(switch.t, fault),
                recovered_after_s=None if recovered is None else round(recovered, STAMP_DIGITS),
                recovery_threshold=threshold,
                fatal=not any(lost.isdisjoint(s) for s in admissible),
            )
        )
    return outcomes


def fault_series(
    messages: Sequence[tuple[str, int, object]],
) -> tuple[list[HealthReport], list[AppliedScheme], np.ndarray, np.ndarray]:
    """The series :func:`fault_outcomes` reads, from a run's decoded messages.

    Args:
        messages: (topic, log time ns, message), as ``reader.read_messages`` yields them.

    Returns:
        (reports, applied schemes, the tracking error's times, the tracking error), times in s
        from the first joint_states stamp (from 0 when there is none).
    """
    from nao_coop_msgs.msg import MotorHealth

    lost_states = {MotorHealth.FAILED, MotorHealth.WEAK}
    by_key: dict[str | None, list] = {}
    for topic, _, msg in messages:
        by_key.setdefault(topic_key(topic), []).append(msg)
    states = [seconds(m.header.stamp) for m in by_key.get("joint_states", [])]
    t0 = min(states) if states else 0.0
    reports = [
        HealthReport(seconds(m.stamp) - t0, m.source, frozenset(n for n, s in zip(m.name, m.state) if s in lost_states))
        for m in by_key.get("motor_health", [])
    ]
    announced = by_key.get("sim_driver/applied_scheme") or by_key.get("actuation_scheme", [])
    unique = {m.sequence: m for m in announced}  # a latched scheme may be recorded twice
    applied = [AppliedScheme(seconds(m.stamp) - t0, m.mask, frozenset(m.actuated_joint_names)) for m in unique.values()]
    status = sorted(by_key.get("controller/status", []), key=lambda m: seconds(m.stamp))
    t = np.array([seconds(m.stamp) - t0 for m in status])
    error = np.array([math.nan if m.stale_input else m.tracking_error for m in status])
    return reports, applied, t, error


def fault_summary(
    messages: Sequence[tuple[str, int, object]],
    faults: Sequence[InjectedFault],
    admissible: Collection[frozenset[str]],
) -> list[dict]:
    """The summary's ``faults``: one record per fault (:class:`FaultOutcome`'s fields), from a run's messages."""
    reports, applied, t, error = fault_series(messages)
    return [asdict(o) for o in fault_outcomes(faults, reports, applied, t, error, admissible)]
