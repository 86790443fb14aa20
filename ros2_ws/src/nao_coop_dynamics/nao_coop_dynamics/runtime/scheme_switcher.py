"""The scheme manager without ROS: a request screened against what is known
(switching.plan_switch over :class:`SwitchInputs`), switched one at a time
(:class:`SwitchTransaction`), answered (switch_transaction's wording), and the automatic
mode's choice. Pure: times and the live parameters (``setting``) are passed in; the node turns
the steps into ActuationScheme messages and the answers into SetScheme responses.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from nao_coop_dynamics.control.switch_transaction import Answer, Phase, Step, SwitchTransaction, switch_answer
from nao_coop_dynamics.control.switching import (
    SwitchContext,
    SwitchPlan,
    auto_choice,
    auto_due,
    is_admissible,
    plan_switch,
)
from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.redundant import RedundantDynamics
from nao_coop_dynamics.runtime.switch_inputs import SwitchInputs
from nao_coop_kinematics.actuation import ActuatedSet
from nao_coop_kinematics.runtime.admissible_schemes import AdmissibleSchemes
from nao_coop_kinematics.schemes import Scheme, SchemeTable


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
            self.peak,
            s("default_strictness"),
            s("default_timeout"),
            s("max_motors"),
            self.redundant,
        )

    def screen(self, requested: str, strictness: int, timeout: float) -> SwitchPlan:
        """A set_scheme request screened (switching.plan_switch): an answer now, or a switch to begin."""
        return plan_switch(requested, strictness, timeout, self.context(), self.dynamics)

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
        choice, info = auto_choice(
            self.dynamics,
            self.redundant,
            self.active,
            self.census.cooperative,
            self.census.admissible,
            list(self.inputs.reference),
            s("singularity_margin"),
            self.peak,
            s("auto_threshold"),
            s("max_motors"),
        )
        return None if choice is None else (choice, info)
