"""The controller's decisions around its law, without ROS: which joint_states a cycle runs on
(the stamp gate), the input's freshness (the watchdog), the scheme of a cycle (the follower),
the reference for its time (the reference buffer), eta so far (power.py's trapezoid) and the
log lines at the edges. Pure: the times are passed in; the lines go to ``emit``.

A cycle is :meth:`ControllerCore.begin`, the law (the node's: compiled or redundant), eta
(``power.add``), the node's messages, then :meth:`ControllerCore.end`, which logs: an rclpy log
call costs up to milliseconds, so no line comes before the cycle's messages but a dropped
stamp's and a restart's. The steady cycle is on the real-time path: nothing here allocates on it
but the reference's interpolation, and the parts' trivial steps are inlined (each Python call
saved is a tenth of a microsecond). A scheme announced between cycles is :meth:`offer`-ed; once
a fault switch is announced (the controller's own, docs/nodes.md "A fault switch"), an
announcement of a lower sequence is ignored: it was made before the fault, for a scheme that may
actuate the lost joint.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from nao_coop_dynamics.model.power import PowerLossIntegral
from nao_coop_dynamics.runtime.controller_edges import ControllerEdges, Report
from nao_coop_dynamics.runtime.reference_buffer import ReferenceBuffer
from nao_coop_kinematics.runtime.log_line import LogLine, Severity
from nao_coop_kinematics.runtime.scheme_follower import Offer, SchemeFollower, superseded_line
from nao_coop_kinematics.runtime.stamp_gate import StampGate, StampVerdict
from nao_coop_kinematics.runtime.watchdog import Watchdog
from nao_coop_kinematics.schemes import SchemeError

# an enum member read from its class costs a third of a microsecond: read once, here
OK, RESTART, WARN = StampVerdict.OK, StampVerdict.RESTART, Severity.WARN
RECOVERED = LogLine("joint_states are back: control resumes", Report.RECOVERED)
NO_JOINTS: tuple[str, ...] = ()


class ControllerCore:
    """The stamp gate, the watchdog, the scheme follower, the reference buffer, eta and the edges.

    Args:
        follower: the scheme in force; one announced is adopted at the next cycle's start.
        rate: the control rate [Hz]: the watchdog's period is one cycle.
        stale_cycles: cycles without joint_states after which the input is stale.
        max_input_age: how far a stamp may be from the node's clock, either way [s].
        emit: where a log line goes (the node's ThrottledLog.emit).
    """

    def __init__(
        self,
        follower: SchemeFollower,
        rate: float,
        stale_cycles: int,
        max_input_age: float,
        emit: Callable[[LogLine], None],
    ):
        self.follower, self.emit = follower, emit
        self.gate = StampGate(max_input_age)
        self.watchdog = Watchdog(1.0 / rate, stale_cycles)
        self.reference = ReferenceBuffer()
        self.power = PowerLossIntegral()  # eta so far
        self.edges = ControllerEdges()
        self.sample: np.ndarray | None = None  # the cycle's reference, (q, qd, qdd) stacked; None: none
        self.adopted = False  # a new scheme adopted at the cycle's start: its line at end()

    def offer(self, mask: str, sequence: int) -> None:
        """A scheme announced on ``actuation_scheme``: adopted at the next cycle; a mask that cannot be
        parsed is ignored, with a line (the fault floor stays), and so is one below the last fault switch."""
        try:
            offer = self.follower.offer(mask, sequence)  # parsed before a fault sequence becomes the floor
        except SchemeError as error:
            self.emit(LogLine(f"actuation_scheme ignored: {error}", "actuation_scheme/bad_scheme", WARN))
            return
        if offer == Offer.SUPERSEDED:
            self.emit(superseded_line(mask, sequence, self.follower.fault_floor))

    @property
    def known_sequence(self) -> int:
        """The highest sequence in force or announced: a fault switch is announced above it."""
        pending = self.follower.pending
        return max(self.follower.sequence, pending[0] if pending is not None else 0, self.follower.fault_floor)

    def begin(self, t: float, now: float, steady: float, tolerance: float) -> bool:
        """A cycle's start, on the joint_states of stamp ``t``.

        Args:
            t: the state's stamp [s].
            now: the node's clock [s] (simulated time in lock-step).
            steady: the steady clock [s], which feeds the watchdog.
            tolerance: how far past the last reference sample it still holds [s].

        Returns:
            Whether a cycle runs on it (False: dropped, its line emitted); then :attr:`sample`
            is the reference for ``t`` (None without one) and :attr:`adopted` tells a new scheme.
        """
        gate = self.gate
        verdict = gate.check(t, now)
        if verdict is not OK:
            if verdict is not RESTART:
                text = f"joint_states dropped: {gate.explain(verdict, t, now)}"
                self.emit(LogLine(text, f"joint_states/{verdict}", WARN))
                return False
            # time going back with the clock is a restarted driver (simulated time from 0):
            # start afresh; the reference is re-streamed for the new time line
            self.emit(LogLine(f"time went back to {t:.3f} s with the clock: the driver restarted"))
            self.power.restart()
            self.reference.clear()
        gate.last = t  # StampGate.accept, and below Watchdog.feed and SchemeFollower's check, inlined
        self.watchdog.last = steady
        if self.edges.stale.active and self.edges.input(False) is not None:
            self.emit(RECOVERED)
        follower = self.follower
        self.adopted = follower.pending is not None and follower.adopt()
        self.sample = self.reference.at(t, tolerance)
        return True

    @property
    def singular_text(self) -> str:
        """The status message, and the line, of a singular cycle."""
        return f"singular configuration for {self.follower.joint_set}: no torque commanded"

    def end(self, commanded: bool, singular: bool = False, saturated_joints: Sequence[str] = NO_JOINTS) -> None:
        """A cycle's end, after its messages: its lines (the scheme adopted, the onsets and clears
        of a singular pose and of a saturation).

        Args:
            commanded: a torque was computed (False: no reference; the edges are left as they were).
            singular: the law found the pose singular (no torque commanded).
            saturated_joints: the names of the joints at their peak torque (the command clamped).
        """
        if self.adopted:
            f = self.follower
            self.emit(LogLine(f"scheme {f.joint_set} adopted (sequence {f.sequence})", "switch"))
        edges = self.edges
        if not commanded or not (singular or saturated_joints or edges.singular.active or edges.saturation.active):
            return  # no torque, or regular and unsaturated as the last cycle: no edge (ControllerEdges.quiet)
        for report in edges.cycle(singular, bool(saturated_joints)):
            if report == Report.SINGULAR:
                self.emit(LogLine(self.singular_text, report, WARN))
            elif report == Report.SINGULAR_CLEAR:
                self.emit(LogLine(f"regular again under {self.follower.scheme}: torque commanded", report))
            elif report == Report.SATURATION:
                joints = ", ".join(saturated_joints)
                self.emit(LogLine(f"peak torque reached on {joints}: the command is clamped", report, WARN))
            else:
                self.emit(LogLine("no motor at its peak torque any more", report))

    def watch(self, steady: float) -> str | None:
        """The watchdog at steady time ``steady`` [s]: the stale status's message (and at the
        onset a line), or None while the input is fresh or before the first torque."""
        watchdog = self.watchdog
        if self.power.last_time is None or not watchdog.stale(steady):
            return None  # not controlling yet, or the input is fresh
        missed = watchdog.missed_cycles(steady)
        if self.edges.input(stale=True) is not None:
            text = f"no joint_states for {missed} cycles: no torque commanded until they come back"
            self.emit(LogLine(text, Report.STALE_INPUT, WARN))
        return f"no joint_states for {missed} cycles"
