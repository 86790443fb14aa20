"""The controller's answer to a lost motor, without ROS: the motors' health, the detector each
cycle, and the precomputed fallback looked up (docs/nodes.md, "A fault switch"). Pure: the times
are passed in; the node converts the outcomes into messages.

A joint found FAILED (by the detector, or reported on ``motor_health``) that the scheme in force
actuates is answered from the fallback table of that scheme (control/fallbacks.py), computed off
the cycle (runtime/fallback_worker.py) and only looked up here:

- ``switch``: a fault switch, announced under a sequence only a fault switch takes
  (switch_transaction's :func:`fault_sequence`), adopted at the next cycle;
- ``redistribute``: a redundant set keeps its scheme and sequence, the lost motor's peak torque
  is 0, and the law's distribution within the peaks puts its share on the others;
- ``best_effort`` (fatal, a regular scheme exists): a fault switch to it, with an error;
- ``hold`` (fatal, none is regular): the scheme stays, the lost joint's torque is zero (its peak
  0), with an error;
- ``pending``: no table for the scheme in force yet: the joint's torque is zero until one comes
  (:meth:`FaultResponse.table_ready`).

A motor the detector finds missing at least ``FAILED_FRACTION`` of the torque commanded to it is
reported FAILED and switched away from, as a cut one: it cannot deliver what the scheme needs (on
MuJoCo a cut motor reads 75-84 % missing, the joint's friction standing in for the rest). One
missing less is reported WEAK: that motor's peak torque is lowered to what it applied, and the
law clamps at it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import NamedTuple

import numpy as np

from nao_coop_dynamics.control.fallbacks import FallbackKind, FallbackTable, JointSet
from nao_coop_dynamics.control.switch_transaction import fault_sequence
from nao_coop_dynamics.runtime.fault_detector import Detection, DetectorState, FaultDetector, Verdict
from nao_coop_dynamics.runtime.motor_health import MotorHealthRecord, MotorState
from nao_coop_kinematics.runtime.log_line import LogLine, Severity

DETECTOR = "detector"  # the source of the detector's reports on motor_health
# a motor found missing at least this fraction of its commanded torque is FAILED (switched away
# from), less is WEAK (its peak lowered): half a motor cannot carry a scheme sized for a whole one
FAILED_FRACTION = 0.5


class Action(StrEnum):
    """What the loop does about a lost motor."""

    SWITCH = "switch"
    REDISTRIBUTE = "redistribute"
    BEST_EFFORT = "best_effort"
    HOLD = "hold"
    PENDING = "pending"

    @property
    def announces(self) -> bool:
        """A fault switch is announced."""
        return self in (Action.SWITCH, Action.BEST_EFFORT)

    @property
    def fatal(self) -> bool:
        return self in (Action.BEST_EFFORT, Action.HOLD)


class HealthReport(NamedTuple):
    """A MotorHealth message's fields (the detector's): stamp [s], source, names, states, peak torques."""

    stamp: float
    source: str
    name: tuple[str, ...]
    state: tuple[int, ...]
    peak_torque: tuple[float, ...]


@dataclass(frozen=True)
class Outcome:
    """What an event leads to.

    Args:
        actions: per lost joint (0-based) answered now, what is done.
        announce: (scheme, sequence) of a fault switch to announce, or None.
        report: the detector's report to publish on motor_health, or None.
        lines: the log lines (the fatal one an ERROR, once).
        error: the fatal loss in force (for /diagnostics), or None.
    """

    actions: tuple[tuple[int, Action], ...] = ()
    announce: tuple[JointSet, int] | None = None
    report: HealthReport | None = None
    lines: tuple[LogLine, ...] = ()
    error: str | None = None


NOTHING = Outcome()


def refusal_kind(error: str) -> str:
    """The kind a refused report is counted and throttled under: ``motor_health/`` and the first
    three words of its reason (each kind of problem a line of its own)."""
    reason = error.split(" refused: ", 1)[-1]
    words = ["".join(ch for ch in w.lower() if ch.isalnum() or ch == "_") for w in reason.split()[:3]]
    return "motor_health/" + "_".join(w for w in words if w)


class FaultResponse:
    """The health, the detector's state, the fallback table in force and the joints answered.

    Args:
        health: the motors' health at start (every motor OK).
        detector: the model's detector, or None (reports only).
    """

    def __init__(self, health: MotorHealthRecord, detector: FaultDetector | None = None):
        self.health = health
        self.detector = detector
        self.detector_state = DetectorState()
        self.table: FallbackTable | None = None  # set from the worker's thread: one assignment
        self.unresolved: set[int] = set()  # lost joints still actuated: pending, or held (fatal)
        self.error: str | None = None
        self.peak = health.peak_torque  # the law's peak torques: 0 for a lost motor, lower for a weak one

    @property
    def failed(self) -> frozenset[int]:
        return self.health.failed

    def name(self, joint: int) -> str:
        return self.health.names[joint]

    def report(
        self,
        stamp: float,
        source: str,
        names: Sequence[str],
        states: Sequence[int],
        peak_torque: Sequence[float],
        temperature: Sequence[float],
        current: JointSet,
        after: int,
    ) -> Outcome:
        """A report from ``motor_health``: checked whole (refused with one WARN line, counted),
        then every joint it newly marks FAILED that ``current`` actuates answered.

        Args:
            stamp, source, names, states, peak_torque, temperature: the message's fields.
            current: the scheme in force.
            after: the highest sequence the controller knows (in force or announced).
        """
        update = self.health.report(stamp, source, names, states, peak_torque, temperature)
        if update.error is not None:
            return Outcome(lines=(LogLine(update.error, refusal_kind(update.error), Severity.WARN),))
        self.health, self.peak = update.health, update.health.peak_torque
        lost = [j for j in update.changed if j in self.failed and j in current.joints]
        return self.respond(lost, current, after)

    def cycle(self, t: float, q: np.ndarray, qd: np.ndarray, tau: np.ndarray, current: JointSet, after: int) -> Outcome:
        """The detector on a cycle's measured state and command (after the command is out).

        Args:
            t: the state's time [s]; q, qd: MDH; tau: the torque commanded (MDH, clamped).
            current: the scheme the command was computed for; after: as for :meth:`report`.
        """
        if self.detector is None:
            return NOTHING
        self.detector_state, detection = self.detector.update(self.detector_state, t, q, qd, tau, current.joints)
        if not detection.alarm:
            return NOTHING
        return self.detected(detection, t, current, after)

    def detected(self, detection: Detection, t: float, current: JointSet, after: int) -> Outcome:
        """An alarm of the detector: a joint isolated is reported (FAILED, or WEAK with its
        estimated peak) and, when lost, answered; an ambiguous or unexplained one is a WARN line."""
        joint = detection.joint
        if detection.verdict != Verdict.ISOLATED or joint is None:
            names = ", ".join(self.name(j) for j in detection.candidates) or "none"
            kind = f"fault/{detection.verdict}"
            return Outcome(lines=(LogLine(f"{detection.message} (joints: {names})", kind, Severity.WARN),))
        if joint in self.failed or joint not in current.joints:
            return NOTHING
        stamp = max(t, self.health.last_stamp or t)  # a report older than the last would be refused
        self.detector_state = DetectorState()  # the next alarm from a clean window, under the answer
        if detection.missing >= FAILED_FRACTION:
            report = HealthReport(stamp, DETECTOR, (self.name(joint),), (int(MotorState.FAILED),), ())
        else:
            peak = min(self.health.own_peak[joint], self.estimated_peak(joint, detection))
            report = HealthReport(stamp, DETECTOR, (self.name(joint),), (int(MotorState.WEAK),), (peak,))
        update = self.health.report(*report, ())
        self.health, self.peak = update.health, update.health.peak_torque
        text = detection.message.replace(f"joint {joint}", self.name(joint), 1)  # the detector's joints are 0-based
        line = LogLine(text, "fault/detected", Severity.WARN)
        if joint not in self.failed:
            return Outcome(report=report, lines=(line,))
        answer = self.respond([joint], current, after)
        return Outcome(answer.actions, answer.announce, report, (line, *answer.lines), answer.error)

    def estimated_peak(self, joint: int, detection: Detection) -> float:
        """A weak motor's peak: what it applied of the last torque commanded to it (>= 0)."""
        last = self.detector_state.last
        commanded = abs(float(last.tau_cmd[joint])) if last is not None else 0.0
        return max(0.0, (1.0 - detection.missing) * commanded)

    def respond(self, lost: Sequence[int], current: JointSet, after: int) -> Outcome:
        """The fallback of each lost joint ``current`` actuates, from the table of ``current``.

        Args:
            lost: the lost joints (0-based) to answer.
            current: the scheme in force.
            after: the highest sequence known: a fault switch is announced above it.
        """
        lost = [j for j in lost if j in current.joints]
        if not lost:
            return NOTHING
        table = self.table
        if table is None or table.current != current or any(table.for_joint(j) is None for j in lost):
            self.unresolved |= set(lost)
            names = ", ".join(self.name(j) for j in lost)
            text = f"{names} lost: no fallback table for {current} yet; its torque is zero until there is one"
            line = LogLine(text, "fault/pending", Severity.WARN)
            return Outcome(tuple((j, Action.PENDING) for j in lost), lines=(line,))
        first = table.for_joint(lost[0])  # two lost at once: the first's fallback if it avoids both, else fatal
        avoids = first.scheme is not None and not set(lost) & set(first.scheme.joints)
        self.unresolved -= set(lost)
        actions = tuple((j, Action.REDISTRIBUTE) for j in lost)
        if avoids and first.kind == FallbackKind.REDISTRIBUTE:
            return Outcome(actions, lines=(LogLine(f"fault: {first.message}", "fault/redistribute", Severity.WARN),))
        if avoids and first.kind == FallbackKind.SWITCH:
            sequence = fault_sequence(after)
            line = LogLine(f"fault switch: {first.message} (sequence {sequence})", "fault/switch", Severity.WARN)
            return Outcome(tuple((j, Action.SWITCH) for j in lost), (first.scheme, sequence), lines=(line,))
        return self.fatal(lost, first.message, first.best_effort, current, after)

    def fatal(
        self, lost: Sequence[int], message: str, best_effort: JointSet | None, current: JointSet, after: int
    ) -> Outcome:
        """No fallback keeps the margin within the peaks: the best-effort scheme, or the scheme in
        force with the lost joints' torque zero; said once at ERROR, and kept for /diagnostics."""
        if best_effort is not None and not set(lost) & set(best_effort.joints):
            sequence = fault_sequence(after)
            self.error = f"{message}: best effort {best_effort} (sequence {sequence}), without the margin or the peaks"
            actions = tuple((j, Action.BEST_EFFORT) for j in lost)
            line = LogLine(self.error, None, Severity.ERROR)
            return Outcome(actions, (best_effort, sequence), lines=(line,), error=self.error)
        self.unresolved |= set(lost)
        self.error = f"{message}: no regular scheme without it; {current} kept, its torque zero"
        actions = tuple((j, Action.HOLD) for j in lost)
        return Outcome(actions, lines=(LogLine(self.error, None, Severity.ERROR),), error=self.error)

    def table_ready(self, table: FallbackTable, current: JointSet, after: int) -> Outcome:
        """A new fallback table (from the worker): the lost joints still actuated and not yet
        switched away from (pending, or held when it was fatal) are answered from it. A table for
        another scheme (one asked for before a switch, come after it) is dropped: it would only
        hide the one in force."""
        if table.current != current:
            return NOTHING
        self.table = table
        waiting = sorted(j for j in self.unresolved if j in current.joints)
        if not waiting:
            return NOTHING
        if self.error is not None and all(table.for_joint(j).kind == FallbackKind.FATAL for j in waiting):
            return NOTHING  # still fatal: said once already
        return self.respond(waiting, current, after)
