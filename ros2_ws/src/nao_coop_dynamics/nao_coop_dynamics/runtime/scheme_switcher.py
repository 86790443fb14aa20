"""The scheme manager without ROS: a request screened against what is known
(switching.plan_switch over :class:`SwitchInputs`), switched one at a time
(:class:`SwitchTransaction`), answered (switch_transaction's wording), and the automatic
mode's choice. Pure: times and the live parameters (``setting``) are passed in; the node turns
the steps into ActuationScheme messages and the answers into SetScheme responses.

A fault switch (the loop's, docs/nodes.md "A fault switch") is ratified: its scheme and sequence
in force, recorded BEST_EFFORT (no check held it back), a switch under way superseded. The motors'
health (``motor_health``) is followed: a scheme that actuates a failed joint is refused with the
reason, skipped by the automatic mode and marked in ``list_schemes``; a weak motor's peak is the
one the torque checks use.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from nao_coop_dynamics.control.switch_transaction import (
    Answer,
    Phase,
    Step,
    SwitchTransaction,
    is_fault_sequence,
    switch_answer,
)
from nao_coop_dynamics.control.switching import (
    Strictness,
    SwitchContext,
    SwitchPlan,
    auto_choice,
    auto_due,
    is_admissible,
    plan_switch,
)
from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.redundant import RedundantDynamics
from nao_coop_dynamics.runtime.motor_health import MotorHealthRecord
from nao_coop_dynamics.runtime.switch_inputs import SwitchInputs
from nao_coop_kinematics.actuation import ActuatedSet, parse_joint_set
from nao_coop_kinematics.runtime.admissible_schemes import AdmissibleSchemes
from nao_coop_kinematics.schemes import Scheme, SchemeError, SchemeTable


class SchemeSwitcher:
    """The scheme in force, the switch under way and the automatic mode's last switch.

    Args:
        table: Table 2.
        joint_names: the robot's, in joint order.
        peak: the peak torques [N m].
        dynamics: the CLIDM of the suite's grasped model.
        redundant: the generalized CLIDM (more than 4 motors), or None.
        census: the admissible schemes.
        active: the scheme in force at start (sequence 0); ValueError when inadmissible.
        setting: a live parameter by name (rest_velocity, singularity_margin, default_strictness,
            default_timeout, max_motors, auto, auto_dwell, auto_threshold).
    """

    def __init__(
        self,
        table: SchemeTable,
        joint_names: Sequence[str],
        peak: np.ndarray,
        dynamics: ClosedLoopDynamics,
        redundant: RedundantDynamics | None,
        census: AdmissibleSchemes,
        active: Scheme | ActuatedSet,
        setting: Callable[[str], object],
    ):
        self.table, self.joint_names, self.peak = table, joint_names, peak
        self.dynamics, self.redundant, self.census, self.setting = dynamics, redundant, census, setting
        if not is_admissible(active, census.admissible):
            raise ValueError(f"initial_scheme: {active} is inadmissible")
        self.active = self.previous = active
        self.inputs = SwitchInputs()
        self.transaction = SwitchTransaction(0)
        self.plan = SwitchPlan(None)  # the switch under way (or the last one)
        self.requested = ""  # its request's scheme, as written
        self.last_switch = -1e9  # when the automatic mode's last switch ended [s]
        self.health = MotorHealthRecord.nominal(joint_names, peak)
        self.fault_switches: list[tuple[int, Scheme | ActuatedSet, Strictness]] = []  # ratified, in order

    @property
    def busy(self) -> bool:
        return self.transaction.busy

    def context(self) -> SwitchContext:
        """What a request is screened against (a singularity further on the plan refuses a switch too)."""
        s = self.setting
        return SwitchContext(
            self.table,
            self.joint_names,
            self.active,
            self.census.admissible,
            self.busy,
            self.inputs.q_measured,
            self.inputs.ahead(),
            s("singularity_margin"),
            self.health.peak_torque,
            s("default_strictness"),
            s("default_timeout"),
            s("max_motors"),
            self.redundant,
        )

    def screen(self, requested: str, strictness: int, timeout: float) -> SwitchPlan:
        """A set_scheme request screened (switching.plan_switch): an answer now, or a switch to begin.
        A scheme that actuates a failed joint is refused first, with the reason."""
        try:
            scheme = parse_joint_set(self.table, requested, self.joint_names)
        except SchemeError:
            scheme = None  # plan_switch says what is wrong with it
        if scheme is not None and (reason := self.failed_reason(scheme)) is not None:
            return SwitchPlan((False, f"refused: {reason}"))
        return plan_switch(requested, strictness, timeout, self.context(), self.dynamics)

    def failed_reason(self, scheme: Scheme | ActuatedSet) -> str | None:
        """Why ``scheme`` cannot be switched to: the failed joints it actuates; None when it actuates none."""
        failed = sorted(self.health.failed & set(scheme.joints))
        if not failed:
            return None
        names = ", ".join(self.joint_names[j] for j in failed)
        return f"{scheme} actuates {names}, whose motor failed (motor_health)"

    def health_report(self, *fields) -> str | None:
        """A motor_health report (MotorHealthRecord.report's arguments): the error line when refused."""
        update = self.health.report(*fields)
        if update.error is None:
            self.health = update.health
        return update.error

    def ratify(self, sequence: int, mask: str, now: float) -> Step | None:
        """A scheme announced on ``actuation_scheme``: a fault switch newer than the scheme in force
        is ratified (see the module); None for any other (the manager's own, an older one).

        Returns:
            The transaction's step (a switch under way ends SUPERSEDED), or None when not ratified.
        """
        if not is_fault_sequence(sequence) or sequence <= self.transaction.active_sequence:
            return None
        try:
            scheme = parse_joint_set(self.table, mask)
        except SchemeError:
            return None
        step = self.transaction.ratify(sequence, now)
        self.active = self.previous = scheme
        self.fault_switches.append((sequence, scheme, Strictness.BEST_EFFORT))
        self.last_switch = now
        return step

    def at_rest(self) -> bool:
        return self.inputs.at_rest(self.setting("rest_velocity"))

    def begin(self, plan: SwitchPlan, requested: str, asap: bool, now: float) -> Step:
        """Start the switch a screening planned (``asap``: without waiting for the reference to rest)."""
        self.plan, self.requested, self.previous = plan, requested, self.active
        return self._settle(self.transaction.begin(now, plan.timeout, not asap, self.at_rest()))

    def tick(self, now: float) -> Step:
        return self._settle(self.transaction.tick(now, self.at_rest()))

    def applied(self, sequence: int, now: float) -> Step:
        """The driver reports ``sequence`` applied."""
        return self._settle(self.transaction.applied(sequence, now))

    def close(self, now: float) -> Step:
        """Shutdown: a switch under way ends as if its time were up."""
        return self._settle(self.transaction.close(now))

    def _settle(self, step: Step) -> Step:
        if step.revert is not None:
            self.active = self.previous
        elif step.outcome == Phase.SWITCHED:
            self.active = self.plan.scheme
        return step

    def answer(self, step: Step, paper_number: int) -> Answer:
        """The answer once the switch ended with ``step`` (``paper_number``: the requested scheme's, 0 if redundant)."""
        return switch_answer(step, self.plan, self.requested, self.previous.mask, paper_number)

    def auto(self, now: float) -> tuple[Scheme | ActuatedSet, dict] | None:
        """The automatic mode at ``now``: the scheme to switch to and its prediction (auto_choice), or None."""
        s = self.setting
        if not auto_due(s("auto"), self.busy, now - self.last_switch, s("auto_dwell"), self.inputs.known):
            return None
        failed = self.health.failed
        choice, info = auto_choice(
            self.dynamics,
            self.redundant,
            self.active,
            [c for c in self.census.cooperative if not failed & set(c.joints)],
            self.census.admissible,
            list(self.inputs.reference),
            s("singularity_margin"),
            self.health.peak_torque,
            s("auto_threshold"),
            s("max_motors"),
        )
        return None if choice is None or failed & set(choice.joints) else (choice, info)
