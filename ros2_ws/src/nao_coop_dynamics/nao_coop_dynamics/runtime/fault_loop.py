"""The controller's fault response beside its cycle, without ROS: the response (runtime/fault_response.py)
with the fallback tables it looks up, kept fresh off the cycle (runtime/fallback_worker.py). Pure:
the times are passed in; the node turns the outcomes into messages.

The first table is computed at start, at the grasp held: no cycle runs without one. Later ones
are asked for every 0.1 s of the node's steady timer (:meth:`FaultLoop.renew`: the worker computes
one when the scheme, the health or the period says so) and taken by the next cycle
(:meth:`FaultLoop.after_cycle`), on the executor's thread.

A lost motor that finds no table for the scheme in force (the worker has not caught up since a
switch: in lock-step the run outpaces it) gets that table computed at once, in the caller's
thread, once per request (0.2 to 0.5 s: in lock-step the plant waits meanwhile, in real time
the cycles of that time are missed, and a WARN line says so), rather than waiting for the worker.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

import numpy as np

from nao_coop_dynamics.control.fallbacks import FallbackTable, JointSet
from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.redundant import RedundantDynamics
from nao_coop_dynamics.runtime.fallback_worker import FallbackWorker, TableRequest, held_reference, table_computer
from nao_coop_dynamics.runtime.fault_detector import DetectorSettings, FaultDetector
from nao_coop_dynamics.runtime.fault_response import NOTHING, Action, FaultResponse, Outcome
from nao_coop_dynamics.runtime.motor_health import MotorHealthRecord
from nao_coop_dynamics.runtime.reference_buffer import ReferenceBuffer
from nao_coop_kinematics.analysis.census import admissibility
from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.model.robot_config import RobotConfig
from nao_coop_kinematics.runtime.admissible_schemes import AdmissibleSchemes
from nao_coop_kinematics.runtime.log_line import LogLine, Severity

SETTLE = 0.3  # [s] how long a scheme or health change holds before its table is asked for


class FaultLoop:
    """The fault response, the newest table from the worker and the last measured pose.

    Args:
        response: the fault response (the health, the detector).
        compute: a table request to its table (fallback_worker.table_computer).
        period: a table older than this is renewed for the reference ahead [s].
        q_start: the pose held at start [rad, MDH]: the first table's hold.
        threaded: False computes every table in the caller's thread (tests).
    """

    def __init__(
        self,
        response: FaultResponse,
        compute: Callable[[TableRequest], FallbackTable],
        period: float,
        q_start: np.ndarray,
        threaded: bool = True,
    ):
        self.response, self.q_last = response, q_start
        self.new_table: FallbackTable | None = None  # set on the worker's thread, taken by the next cycle
        # threaded: a change is asked for once it has held SETTLE (a flood of switches costs no tables)
        self.tables = FallbackWorker(compute, self.take_table, period, threaded, SETTLE if threaded else 0.0)
        self.reference = ReferenceBuffer()  # the controller's buffer, as last passed in (start, renew)
        self.forced_key: tuple | None = None  # the last request computed at once for a pending loss

    def take_table(self, table: FallbackTable) -> None:
        self.new_table = table  # one assignment: atomic under the GIL

    def table_request(self, current: JointSet, reference: ReferenceBuffer) -> TableRequest:
        """The table due now: for ``current``, the buffered reference ahead (a hold at the last
        measured pose when fewer than two samples), the peaks and the lost joints."""
        ahead = [(t, (s[0], s[1], s[2])) for t, s in zip(list(reference.times), list(reference.samples))]
        held = ahead if len(ahead) >= 2 else held_reference(0.0, self.q_last)
        return TableRequest(current, held, self.response.peak.copy(), self.response.failed)

    def start(self, current: JointSet, reference: ReferenceBuffer, now: float) -> None:
        """The first table, computed now in the caller's thread."""
        self.reference = reference
        self.tables.compute_now(self.table_request(current, reference), now)

    def renew(self, current: JointSet, reference: ReferenceBuffer, now: float) -> None:
        """Ask the worker for a table when one is due (steady time ``now`` [s])."""
        self.reference = reference
        self.tables.request(self.table_request(current, reference), now)

    def after_cycle(
        self, t: float, q: np.ndarray, qd: np.ndarray, tau: np.ndarray, current: JointSet, known: int, now: float
    ) -> list[Outcome]:
        """Off the cycle's path (its messages are out): a new table taken, then the detector.

        Args:
            t: the state's time [s]; q, qd: MDH; tau: the torque commanded (MDH).
            current: the scheme in force; known: the highest sequence known (in force or announced).
            now: the steady time [s] (a table computed at once counts as the worker's).

        Returns:
            What each led to, NOTHING left out.
        """
        self.q_last, response, outcomes = q, self.response, []
        if (table := self.new_table) is not None:
            self.new_table = None
            outcomes.append(response.table_ready(table, current, known))
        outcomes += self.unblocked(response.cycle(t, q, qd, tau, current, known), current, known, now)
        return [o for o in outcomes if o is not NOTHING]

    def report(
        self,
        fields: tuple[float, str, Sequence[str], Sequence[int], Sequence[float], Sequence[float]],
        current: JointSet,
        known: int,
        now: float,
    ) -> list[Outcome]:
        """A ``motor_health`` report (FaultResponse.report's message fields), a pending loss unblocked.

        Args:
            fields: (stamp, source, names, states, peak_torque, temperature) of the message.
            current, known: as for :meth:`after_cycle`; now: the steady time [s].
        """
        outcomes = self.unblocked(self.response.report(*fields, current, known), current, known, now)
        return [o for o in outcomes if o is not NOTHING]

    def unblocked(self, outcome: Outcome, current: JointSet, known: int, now: float) -> list[Outcome]:
        """A loss left pending (no table for ``current``) answered from a table computed at once,
        once per request; the pending line replaced by one saying the loop had to compute it."""
        if not any(action == Action.PENDING for _, action in outcome.actions):
            return [outcome]
        request = self.table_request(current, self.reference)
        if request.key() == self.forced_key:
            return [outcome]  # computed at once already and still none: the worker's next is waited for
        self.forced_key, started = request.key(), time.perf_counter()
        self.tables.compute_now(request, now)
        table, self.new_table = self.new_table, None
        if table is None or table.current != current:  # the computation failed (the worker's error says why)
            return [outcome]
        took = 1e3 * (time.perf_counter() - started)
        text = f"no fallback table for {current} yet: computed at once in the loop's thread ({took:.0f} ms)"
        line = LogLine(text, "fault/table_at_once", Severity.WARN)
        lines = tuple(x for x in outcome.lines if x.kind != "fault/pending") + (line,)
        held = Outcome(outcome.actions, outcome.announce, outcome.report, lines, outcome.error)
        return [held, self.response.table_ready(table, current, known)]

    def stop(self) -> bool:
        """End the table worker's thread; True once it has ended."""
        return self.tables.stop()


class NoFaultResponse:
    """What a controller without fault detection keeps of the response: the peaks, none lost."""

    def __init__(self, peak: np.ndarray):
        self.peak = np.asarray(peak, dtype=float)


class NoFaultLoop:
    """The fault loop of a robot it does not cover yet (a described robot): no detector, no
    fallback tables, nothing to act on; the controller says so once at its start."""

    def __init__(self, peak: np.ndarray):
        self.response = NoFaultResponse(peak)

    def start(self, current, reference, now: float) -> None:
        pass

    def renew(self, current, reference, now: float) -> None:
        pass

    def after_cycle(self, t, q, qd, tau, current, known: int, now: float) -> list[Outcome]:
        return []

    def report(self, fields, current, known: int, now: float) -> list[Outcome]:
        return []

    def stop(self) -> bool:
        return True


def suite_fault_loop(
    config: RobotConfig,
    dynamics: ClosedLoopDynamics,
    redundant: RedundantDynamics | None,
    values,
    margin: Callable[[], float],
    threaded: bool = True,
) -> FaultLoop:
    """The suite's fault loop as the controller's parameters say.

    Args:
        config: the robot; dynamics, redundant: the controller's model.
        values: the controller's parameters at start (fault_detection, fault_threshold,
            fallback_period, grasp_nao, rate: the detector judges only cycles one period long).
        margin: the live fallback_margin, read at each table.
        threaded: as for :class:`FaultLoop`.
    """
    health = MotorHealthRecord.nominal(config.joint_names, config.peak_torque)
    settings = DetectorSettings(threshold=values.fault_threshold, period=1.0 / values.rate)
    detector = FaultDetector(dynamics.model, dynamics.friction, settings) if values.fault_detection else None
    census = AdmissibleSchemes(admissibility(build_model(config), config.lower_mdh, config.upper_mdh))
    compute = table_computer(dynamics, redundant, census, config.joint_names, margin)
    q_start = config.from_nao(np.asarray(values.grasp_nao, float))
    return FaultLoop(FaultResponse(health, detector), compute, values.fallback_period, q_start, threaded)
