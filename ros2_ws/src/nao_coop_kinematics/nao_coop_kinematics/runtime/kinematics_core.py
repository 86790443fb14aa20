"""The kinematics node's cycle without ROS: which joint_states it runs on (the stamp gate), the
scheme it works under (the follower, with its fault rule), the reference samples due and what
they carry, the passive joints solved (warm-started from the last valid solve) and the
reference decisions around them (reference_keeper.py). Pure: the times are passed in, the lines
go to ``emit``.

A cycle on a measured state is :meth:`KinematicsCore.start` (None: dropped), the node's
``reference`` messages for :meth:`KinematicsCore.due`, its passive joints when
:meth:`KinematicsCore.passive` solves them, then :meth:`KinematicsCore.end`; the node carries
out each Outcome where it comes (the plan it publishes starts at the stream's time then).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import NamedTuple

import numpy as np

from nao_coop_kinematics.actuation import ActuatedSet
from nao_coop_kinematics.model.robot_config import RobotConfig
from nao_coop_kinematics.planning.recovery import TrackingMonitor
from nao_coop_kinematics.planning.reference_streamer import ReferenceStreamer
from nao_coop_kinematics.runtime.kinematics_chain import KinematicsChain
from nao_coop_kinematics.runtime.log_line import LogLine, Severity
from nao_coop_kinematics.runtime.passive_joints import PassiveJoints, solve_passive
from nao_coop_kinematics.runtime.reference_keeper import Outcome, ReferenceKeeper
from nao_coop_kinematics.runtime.scheme_follower import Offer, SchemeFollower, superseded_line
from nao_coop_kinematics.runtime.stamp_gate import StampGate, StampVerdict
from nao_coop_kinematics.schemes import Scheme, SchemeError

WARN = Severity.WARN


class ReferenceSample(NamedTuple):
    """A ``reference`` message's content: the sample for ``stamp`` (MDH) and its closure figures.

    Attributes:
        stamp: the time it is for [s].
        q, qd, qdd: the reference (all joints, model angles).
        residual: the closure residual at ``q``.
        sigma: sigma of J_s,dep at ``q`` under the m-joint scheme in force.
    """

    stamp: float
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    residual: float
    sigma: float


class KinematicsCore:
    """The kinematics node's decisions, each event's answer returned.

    Args:
        config: the robot as the messages name it (joint names, their angles <-> the model's).
        follower: the scheme at start; NAO's redundant sets' stand-ins are chosen here (:meth:`stand_in`).
        chain: the closed chain (runtime/kinematics_chain.py: NAO's at its grasp, or a described
            pair's); the reference rests at its ``q_rest``.
        rate: the control rate [Hz]: one reference sample per step.
        lookahead: samples streamed ahead of the measured time.
        passive_rate: most passive-joint solves per second of measured time (0: at every state).
        monitor: lost tracking (recover_threshold, recover_cycles).
        max_input_age: how far a stamp may be from the node's clock, either way [s].
        setting: a live parameter by name (reference_keeper.py's, and singularity_margin).
        clock: steady time [s] (the crossing search's deadline).
        manager_ready: whether the scheme manager's set_scheme answers.
        demo: the demo trajectory: offsets (the messages' angles), each move's duration [s], moves.
        emit: where a log line goes (the node's ThrottledLog.emit).
    """

    def __init__(
        self,
        config: RobotConfig,
        follower: SchemeFollower,
        chain: KinematicsChain,
        rate: float,
        lookahead: int,
        passive_rate: float,
        monitor: TrackingMonitor,
        max_input_age: float,
        setting: Callable[[str], object],
        clock: Callable[[], float],
        manager_ready: Callable[[], bool],
        demo: tuple[Sequence[float], float, int],
        emit: Callable[[LogLine], None],
    ):
        self.config, self.follower, self.setting, self.emit = config, follower, setting, emit
        self.gate = StampGate(max_input_age)
        self.chain, self.kernel, self.census = chain, chain.kernel, chain.census
        self.q_grasp = chain.q_rest
        self.stream = ReferenceStreamer(self.q_grasp, 1.0 / rate, lookahead, passive_rate)
        args = (config, chain, self.stream, follower, monitor, setting)
        self.keeper = ReferenceKeeper(*args, clock, manager_ready, demo)
        if self.census is not None:  # a described pair's set stands for itself
            follower.choose_with(self.stand_in)
        self.q_solved = self.q_grasp.copy()  # the last valid passive solve: the next one's start
        self.switched = False  # a new scheme adopted at this cycle's start: watched at its end

    def stand_in(self, joint_set: ActuatedSet) -> Scheme:
        """A redundant set's 4-joint scheme, chosen at the measured pose (the grasp before any)."""
        q = self.q_grasp if self.keeper.q_measured is None else self.keeper.q_measured
        scheme, warning = self.census.stand_in(joint_set, lambda m: self.kernel.sigma(q, m))
        if warning is not None:
            self.emit(warning)
        return scheme

    def offer(self, mask: str, sequence: int) -> Offer | None:
        """A scheme announced on ``actuation_scheme``: adopted at the next cycle; one that cannot
        be parsed (None) or below the last fault switch is ignored, with a line."""
        try:
            offer = self.follower.offer(mask, sequence)
        except SchemeError as error:
            self.emit(LogLine(f"actuation_scheme ignored: {error}", "actuation_scheme/bad_scheme", WARN))
            return None
        if offer == Offer.SUPERSEDED:
            self.emit(superseded_line(mask, sequence, self.follower.fault_floor))
        return offer

    def start(self, t: float, now: float) -> Outcome | None:
        """A cycle's start on the measured state of stamp ``t`` at the node's clock ``now`` [s].

        Returns:
            None when the stamp is dropped (its line emitted); else the outcome (the demo at the
            first state), a scheme announced since the last cycle adopted.
        """
        verdict = self.gate.admit(t, now, self._warn)
        if verdict is None:
            return None
        self.switched, outcome = self.keeper.begin_cycle(t, verdict == StampVerdict.RESTART)
        return outcome

    def due(self, t: float) -> list[ReferenceSample]:
        """The reference samples due at measured time ``t``, under the scheme in force."""
        scheme, kernel = self.follower.scheme, self.kernel
        return [
            ReferenceSample(stamp, q, qd, qdd, kernel.residual(q), kernel.sigma(q, scheme))
            for stamp, (q, qd, qdd) in self.stream.due(t)
        ]

    def actuated_flags(self) -> list[bool]:
        """Which of the joints are actuated (all k of a redundant set)."""
        actuated = self.follower.joint_set.actuated
        return [j in actuated for j in range(len(self.config.joint_names))]

    def passive(self, t: float, q: np.ndarray, qd: np.ndarray) -> PassiveJoints | None:
        """The passive joints from the measured ones (MDH) when a solve is due at ``t`` (else
        None); a valid solve is the next one's start, an invalid one's warning is emitted."""
        if not self.stream.passive_due(t):
            return None
        scheme, margin = self.follower.scheme, self.setting("singularity_margin")
        solved = solve_passive(self.kernel, self.chain.nearest, scheme, q, qd, self.q_solved, margin)
        if solved.valid:
            self.q_solved = solved.state.q
        else:
            self.emit(solved.warning)
        return solved

    def end(self, t: float, q: np.ndarray) -> Outcome:
        """The cycle's end: re-planned when tracking is lost, or a scheme adopted far from the reference."""
        return self.keeper.watch(t, q, self.switched)

    def _warn(self, kind: str, text: str) -> None:
        self.emit(LogLine(text, kind, WARN))
