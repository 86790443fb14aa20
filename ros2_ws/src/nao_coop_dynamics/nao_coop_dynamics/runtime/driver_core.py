"""The simulated driver's decisions around its plant, without ROS: a command checked whole (its
joints by name, then the protocol: runtime/driver_protocol.py), the scheme it applies, the step
the protocol allows (sim/stepper.py's, under the command or damping alone), the round trips and
the lines. Pure: the times are passed in; the lines go to ``emit``; what to publish is returned.

Each event (:meth:`DriverCore.announce`, :meth:`DriverCore.command`, :meth:`DriverCore.tick`,
:meth:`DriverCore.watch`) returns a :class:`Reaction`: the scheme just applied (to announce on
``sim_driver/applied_scheme``) and whether the state is published (on ``/clock`` too).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, NamedTuple, Protocol

import numpy as np

from nao_coop_dynamics.runtime.driver_protocol import Announcement, CommandVerdict, DriverProtocol, StepVerdict
from nao_coop_dynamics.runtime.round_trips import RoundTrips
from nao_coop_kinematics.runtime.joint_states import JointStateError, order_by_name
from nao_coop_kinematics.runtime.log_line import LogLine, Severity


class Stepper(Protocol):
    """What the core needs of the plant's stepper (sim/stepper.py's Stepper)."""

    plant: Any
    step_count: int

    def step(self, tau, damping: float, free_substep: float, runaway_speed: float, joint_stops: bool) -> Any: ...

    def motor_torque(self, effort_nao: np.ndarray, actuated: Sequence[int]) -> np.ndarray: ...


class Incoming(NamedTuple):
    """A command's fields as the core reads them (an EffortCommand's, or one handed in-process).

    Attributes:
        name: the joints' names.
        effort: their torques [N m], NAO's signs, in ``name``'s order.
        answered: the stamp of the joint_states it answers [s].
        sequence: the scheme sequence it was computed under.
    """

    name: Sequence[str]
    effort: Sequence[float]
    answered: float
    sequence: int


class Reaction(NamedTuple):
    """What the node publishes after an event.

    Attributes:
        applied: the scheme just applied (announce it), or None.
        publish: publish the state (a step, or the state offered again).
        clock: publish it on ``/clock`` too (lock-step; a state offered again only at time 0).
    """

    applied: Announcement | None = None
    publish: bool = False
    clock: bool = False


NOTHING = Reaction()


class DriverCore:
    """The driver's protocol driving its stepper.

    Args:
        protocol: the sequence, pending and early commands, and holding (its scheme at start applied).
        stepper: the plant at the driver's rate.
        joint_names: the joints in the core's order.
        setting: a live parameter by name (command_timeout, start_commands, lockstep_timeout,
            stale_damping, free_substep, runaway_speed, joint_stops).
        emit: where a log line goes (the node's ThrottledLog.emit).
        steady: the steady time at start [s] (lock-step: the silence is counted from it until the first step).
    """

    def __init__(
        self,
        protocol: DriverProtocol,
        stepper: Stepper,
        joint_names: Sequence[str],
        setting: Callable[[str], Any],
        emit: Callable[[LogLine], None],
        steady: float,
    ):
        self.protocol, self.stepper, self.joint_names, self.setting, self.emit = (
            protocol,
            stepper,
            joint_names,
            setting,
            emit,
        )
        self.lockstep = protocol.lockstep
        self.command_at: tuple[float, np.ndarray] | None = None  # real time: (steady receive time, tau MDH)
        self.waiting_since = steady  # lock-step: steady time of the last step
        self.round_trips = RoundTrips()  # real time: joint_states stamp -> its command here

    def announce(self, sequence: int, mask: str, message: Any, now: float, steady: float, ready: bool) -> Reaction:
        """A scheme announced on ``actuation_scheme``; an early command for it is taken now, as :meth:`command`."""
        released = self.protocol.announce(sequence, mask, message, self._warn).released
        return NOTHING if released is None else self.command(released, now, steady, ready)

    def command(self, incoming: Incoming, now: float, steady: float, ready: bool) -> Reaction:
        """A command at the node's time ``now`` and steady time ``steady`` [s]; ``ready``: every
        participant listens (lock-step: the first state is offered again once they all do)."""
        if self.lockstep and self.stepper.step_count == 0:
            start = self.protocol.lockstep_start(ready)
            if start is not None:
                return self._act(start, None, steady)
        applied, tau = self._torque(incoming, now)
        if tau is None:
            return Reaction(applied)
        if self.lockstep:
            return self._act(self.protocol.commanded(), tau, steady)._replace(applied=applied)
        self.command_at = (steady, tau)
        return Reaction(applied)

    def tick(self, ready: bool, steady: float) -> Reaction:
        """Real time, at the step timer; ``ready``: the run has started or every participant listens."""
        ready = ready or self.stepper.step_count > 0
        at, tau = self.command_at or (None, None)
        s = self.setting
        return self._act(self.protocol.tick(ready, steady, at, s("command_timeout"), s("start_commands")), tau, steady)

    def watch(self, steady: float) -> Reaction:
        """Lock-step, at the watch timer: the state offered again now and then, a free step after a silence."""
        verdict = self.protocol.watch(
            self.stepper.step_count > 0, steady - self.waiting_since, self.setting("lockstep_timeout")
        )
        return self._act(verdict, None, steady)

    def _torque(self, incoming: Incoming, now: float) -> tuple[Announcement | None, np.ndarray | None]:
        """(the scheme the command applied, its torque (MDH, the actuated joints)), each None
        when there is none: checked whole before it applies a scheme; a dropped one has a line."""
        try:
            effort = order_by_name(incoming.name, incoming.effort, self.joint_names, "effort")
        except JointStateError as error:
            self._warn(f"controller/commands/{error.kind}", f"command dropped: {error}")
            return None, None
        answered = incoming.answered
        verdict = self.protocol.command(
            incoming.sequence, answered, now, self.setting("command_timeout"), incoming, self._warn
        )
        if verdict == CommandVerdict.OLD_COMMAND:
            return None, None
        if not self.lockstep:
            self.round_trips.record(now - answered)
        applied = self.protocol.applied
        switched = None
        if verdict == CommandVerdict.SWITCH:
            self.stepper.plant.set_scheme(applied.scheme.actuated)
            self.emit(LogLine(f"applied scheme {applied.message.mask} (sequence {applied.sequence})"))
            switched = applied
        if not verdict.taken:
            return switched, None  # dropped, or early: taken when its scheme is announced
        return switched, self.stepper.motor_torque(effort, applied.scheme.actuated)

    def _act(self, verdict: StepVerdict, tau: np.ndarray | None, steady: float) -> Reaction:
        """What the protocol says: nothing, the state offered again, or a step (a line when commands stop or resume)."""
        if verdict == StepVerdict.HOLD:
            return Reaction(publish=True, clock=self.stepper.step_count == 0)  # (a subscriber may have joined late)
        if not verdict.steps:
            return NOTHING
        if (line := self.protocol.step_line(verdict)) is not None:
            self.emit(line)
        s = self.setting
        step = self.stepper.step(
            tau if verdict.commanded else None,
            s("stale_damping"),
            s("free_substep"),
            s("runaway_speed"),
            s("joint_stops"),
        )
        for warning, kind, text in step.lines:
            self.emit(LogLine(text, kind, Severity.WARN if warning else Severity.INFO))
        self.waiting_since = steady
        return Reaction(publish=True, clock=True)

    def _warn(self, kind: str, text: str) -> None:
        self.emit(LogLine(text, kind, Severity.WARN))
