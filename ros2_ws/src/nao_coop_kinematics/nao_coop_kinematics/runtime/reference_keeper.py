"""What the kinematics node decides about its reference, without ROS: the demo at the first
state, goals (refused, planned, or crossed under another scheme), holds and recovery when
tracking is lost. Each event returns an :class:`Outcome` (lines to log, whether the plan
changed, a switch to request), so that the node only converts messages and publishes.

Pure: the planner, the live parameters (``setting``), the clock of the crossing search and
whether the scheme manager answers are passed in.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from nao_coop_kinematics.model.robot_config import RobotConfig
from nao_coop_kinematics.planning.goal import GoalError, parse_goal
from nao_coop_kinematics.planning.recovery import TrackingMonitor, recovery_path
from nao_coop_kinematics.planning.reference import PlanningError, ReferencePath, plan_path
from nao_coop_kinematics.planning.reference_streamer import ReferenceStreamer
from nao_coop_kinematics.planning.scheme_crossing import Crossing, CrossingSearch, CrossingStep, crossing_candidates
from nao_coop_kinematics.runtime.kinematics_chain import KinematicsChain
from nao_coop_kinematics.runtime.log_line import LogLine, Severity
from nao_coop_kinematics.runtime.scheme_follower import SchemeFollower
from nao_coop_kinematics.schemes import Scheme

INVALID, UNPLANNABLE = "kinematics/joint_trajectory/invalid", "kinematics/joint_trajectory/unplannable"
SUPERSEDED = "kinematics/joint_trajectory/superseded"


@dataclass(frozen=True)
class Outcome:
    """What an event leads to.

    Attributes:
        lines: to log, in order.
        plan_changed: the plan ahead changed: publish it again.
        request: a switch to ask the scheme manager for (STRICT, at once); its answer goes to
            :meth:`ReferenceKeeper.answered` with ``search``.
        search: the crossing search ``request`` belongs to.
    """

    lines: tuple[LogLine, ...] = ()
    plan_changed: bool = False
    request: CrossingStep | None = None
    search: CrossingSearch | None = None
    recovery: RecoveryJob | None = None

    def then(self, other: Outcome) -> Outcome:
        """This outcome followed by ``other``."""
        return Outcome(
            self.lines + other.lines,
            self.plan_changed or other.plan_changed,
            other.request or self.request,
            other.search or self.search,
            other.recovery or self.recovery,
        )


@dataclass(frozen=True)
class RecoveryJob:
    """A way back to plan off the cycle (runtime/plan_worker.py), while the reference holds at
    ``q_from``; its result goes to :meth:`ReferenceKeeper.recovered`.

    Attributes:
        why: what lost the tracking (the log line's start).
        scheme: the scheme it is planned under.
        q_from: the measured, closed configuration the reference holds at.
        timeline: the hold's timeline, and ``segments`` its count: a result is used only while
            the reference is still that hold (no goal, hold or other recovery since).
        plan: computes the path (None: no way back), on the planner's own kernel.
    """

    why: str
    scheme: Scheme
    q_from: np.ndarray
    timeline: object
    segments: int
    plan: Callable[[], ReferencePath | None]


NOTHING = Outcome()


def refused(kind: str, text: str) -> Outcome:
    return Outcome((LogLine(text, kind, Severity.WARN),))


class ReferenceKeeper:
    """The kinematics node's reference decisions.

    Args:
        config: the robot as the messages name it (joint names, the messages' angles <-> the model's).
        chain: the closed chain planned on (its closure, ranges and cooperative schemes: a
            crossing's candidates).
        stream: the streamed reference.
        follower: the scheme in force.
        monitor: lost tracking.
        setting: a live parameter by name (singularity_margin, max_goal_duration, auto_scheme,
            auto_search_time, recover_threshold, recover_speed).
        clock: steady time [s], the crossing search's deadline.
        manager_ready: whether the scheme manager's set_scheme answers.
        demo: the demo trajectory: offsets of the actuated joints (the messages' angles), each
            move's duration [s], moves.
    """

    def __init__(
        self,
        config: RobotConfig,
        chain: KinematicsChain,
        stream: ReferenceStreamer,
        follower: SchemeFollower,
        monitor: TrackingMonitor,
        setting: Callable[[str], object],
        clock: Callable[[], float],
        manager_ready: Callable[[], bool],
        demo: tuple[Sequence[float], float, int],
    ):
        self.config, self.chain, self.kernel = config, chain, chain.kernel
        self.stream, self.follower, self.monitor = stream, follower, monitor
        self.cooperative, self.setting, self.clock, self.manager_ready = (
            chain.cooperative,
            setting,
            clock,
            manager_ready,
        )
        self.demo = demo
        self.q_measured: np.ndarray | None = None

    def plan(self, q_start: np.ndarray, q_act_goal: np.ndarray, duration: float, scheme: Scheme | None = None):
        """A checked path (plan_path) under ``scheme``, the one in force by default."""
        return plan_path(
            self.kernel,
            scheme or self.follower.scheme,
            q_start,
            q_act_goal,
            duration,
            self.stream.dt,
            self.chain.lower,
            self.chain.upper,
            self.setting("singularity_margin"),
        )

    # ---------------------------------------------------------------- the cycle
    def begin_cycle(self, t: float, restarted: bool) -> tuple[bool, Outcome]:
        """A measured state at ``t``, before the samples due are streamed.

        Args:
            t: its time [s].
            restarted: time went back with the clock (a restarted driver, simulated time from 0).

        Returns:
            Whether a new scheme was adopted at this cycle, and the outcome (the demo at the first state).
        """
        outcome = NOTHING
        if restarted:
            outcome = Outcome((LogLine(f"time went back to {t:.3f} s: the reference starts again"),))
            self.stream.reset()
        switched = self.follower.adopt()
        if self.stream.begin(t):
            outcome = outcome.then(self.plan_demo(t))
        return switched, outcome

    def plan_demo(self, start: float) -> Outcome:
        """The demo trajectory from ``start``: to the offsets and back, ``moves`` moves."""
        offsets, duration, moves = self.demo
        act = self.follower.scheme.actuated
        moved = np.zeros(len(self.stream.q_rest))
        moved[act] = offsets
        offsets = self.config.rate_from_nao(moved)[act]  # the messages' signs -> the model's
        q_rest = self.stream.q_rest[act]
        goals = [q_rest + (offsets if move % 2 == 0 else 0.0) for move in range(moves)]
        try:
            self.stream.plan_demo(start, lambda q, goal: self.plan(q, goal, duration), goals)
        except PlanningError as error:
            return Outcome((LogLine(f"demo trajectory refused: {error}", severity=Severity.ERROR),))
        return Outcome(plan_changed=True)

    def watch(self, t: float, q: np.ndarray, switched: bool) -> Outcome:
        """After the cycle: re-plan when tracking is lost, or when a scheme is adopted far from the reference."""
        self.q_measured = q
        error = self.stream.tracking_error(t, q, self.follower.scheme.actuated)
        self.monitor.threshold = self.setting("recover_threshold")
        lost = self.monitor.update(error)
        if lost or (switched and error > self.monitor.threshold):
            return self.recover(f"{'tracking lost' if lost else 'scheme adopted'} ({error:.3f} rad from the reference)")
        return NOTHING

    def recover(self, why: str) -> Outcome:
        """Hold at the measured pose, and ask for a way back to where the reference was going
        (planned off the cycle: :attr:`Outcome.recovery`, then :meth:`recovered`)."""
        scheme, q, goal = self.follower.scheme, self.q_measured.copy(), self.stream.timeline.end_configuration()
        dt, lower, upper = self.stream.dt, self.chain.lower, self.chain.upper
        margin, speed, kernel = self.setting("singularity_margin"), self.setting("recover_speed"), self.chain.planner
        self.stream.restart(q)
        timeline = self.stream.timeline
        job = RecoveryJob(
            why, scheme, q, timeline, len(timeline.segments),
            lambda: recovery_path(kernel, scheme, q, goal, dt, lower, upper, margin, speed),
        )  # fmt: skip
        text = f"{why}: holding at the measured pose while the way back is planned"
        return Outcome((LogLine(text, "recovery/planning"),), plan_changed=True, recovery=job)

    def recovered(self, job: RecoveryJob, path: ReferencePath | None, failed: str | None = None) -> Outcome:
        """A way back planned for ``job``: streamed from the hold on; dropped if the reference
        changed meanwhile; planned again if the scheme did."""
        timeline = self.stream.timeline
        if timeline is not job.timeline or len(timeline.segments) != job.segments:
            return NOTHING  # a goal, a hold or a newer recovery came first: the reference is theirs
        scheme = self.follower.scheme
        if tuple(scheme.actuated) != tuple(job.scheme.actuated):
            return self.recover(f"{job.why}; {scheme} adopted meanwhile")
        if path is None:
            reason = f"planning failed ({failed})" if failed else f"no way back can be planned under {scheme}"
            line = LogLine(f"{job.why}; {reason}: the reference holds at the measured pose", "recovery/hold")
            return Outcome((line,))
        start = self.stream.restart(job.q_from, path)
        text = f"{job.why}: re-planned from the measured state, back in {path.duration:.2f} s from t = {start:.2f} s"
        return Outcome((LogLine(text, "recovery/replanned"),), plan_changed=True)

    def hold_at(self, q: np.ndarray, why: str) -> Outcome:
        """The reference holds at rest at ``q`` from the next sample on."""
        self.stream.restart(q)
        return Outcome(
            (LogLine(f"{why}: the reference holds at the measured pose", "recovery/hold"),), plan_changed=True
        )

    def hold(self) -> tuple[bool, str, Outcome]:
        """``kinematics/hold``: (success, the answer's message, the outcome)."""
        if self.q_measured is None or self.stream.t0 is None:
            return False, "no joint_states yet: nothing to hold", NOTHING
        outcome = self.hold_at(self.q_measured, "hold requested")
        return True, f"holding at the measured pose under {self.follower.scheme}", outcome

    # ---------------------------------------------------------------- goals
    def goal(self, names: Sequence[str], last: tuple[Sequence[float], float] | None) -> Outcome:
        """A goal on ``kinematics/joint_trajectory``.

        Args:
            names: the trajectory's joint names.
            last: its last point's positions (NAO) and time from start [s]; None without points.
        """
        if last is None:
            return refused(INVALID, "joint_trajectory refused: no points")
        scheme = self.follower.scheme
        try:
            goal = parse_goal(
                names, last[0], last[1], self.config.joint_names, scheme, self.setting("max_goal_duration")
            )
        except GoalError as error:
            return refused(INVALID, f"joint_trajectory refused: {error}")
        q_goal, timeline = self.config.from_nao(goal.q_nao), self.stream.timeline
        try:
            path = self.plan(timeline.end_configuration(), q_goal[scheme.actuated], goal.duration)
        except PlanningError as error:
            if not self.setting("auto_scheme"):
                return refused(UNPLANNABLE, f"joint_trajectory refused: {error}")
            candidates = crossing_candidates(self.cooperative, scheme, goal.given)
            deadline = self.clock() + self.setting("auto_search_time")
            q_from, version = timeline.end_configuration(), len(timeline.segments)
            search = CrossingSearch(candidates, q_goal, goal.duration, str(error), q_from, version, deadline)
            return self.cross(search, self.next_switch(search))
        start = self.stream.append(path)
        return Outcome((LogLine(f"joint_trajectory accepted: {goal.duration:.2f} s from t = {start:.2f} s"),), True)

    def next_switch(self, search: CrossingSearch) -> CrossingStep:
        """The crossing search's next step: the next candidate that plans, if any."""

        def plan(scheme: Scheme) -> ReferencePath:
            return self.plan(search.q_from, search.goal[scheme.actuated], search.duration, scheme)

        return search.start(plan, self.clock, self.manager_ready())

    def cross(self, search: CrossingSearch, step: CrossingStep) -> Outcome:
        """What the crossing search says next: refused, dropped, accepted, or a switch to request
        (the scheme manager checks the pose and the torques; the goal starts once applied)."""
        if step.action == Crossing.REFUSED:
            return refused(UNPLANNABLE, step.message)
        if step.action == Crossing.SUPERSEDED:
            return refused(
                SUPERSEDED, "joint_trajectory dropped: another goal came first while the scheme was switched"
            )
        if step.action == Crossing.ACCEPTED:
            start = self.stream.append(step.path)
            text = (
                f"joint_trajectory accepted under {step.scheme}: {step.path.duration:.2f} s from "
                f"t = {start:.2f} s ({step.message})"
            )
            return Outcome((LogLine(text),), plan_changed=True)
        text = (
            f"joint_trajectory: not followable under {self.follower.scheme} ({search.reason}); "
            f"planned under {step.scheme}, switching"
        )
        return Outcome((LogLine(text),), request=step, search=search)

    def answered(self, search: CrossingSearch, request: CrossingStep, ok: bool, message: str) -> Outcome:
        """The scheme manager's answer to ``request``: the goal starts, is dropped, or the search goes on."""
        timeline = self.stream.timeline
        step = search.answered(request, ok, message, len(timeline.segments), timeline.end_configuration())
        return self.cross(search, step or self.next_switch(search))
