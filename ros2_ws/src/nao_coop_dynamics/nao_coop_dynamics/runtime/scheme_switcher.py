"""The scheme manager without ROS: a request screened against what is known
(switching.plan_switch over :class:`SwitchInputs`), switched one at a time
(:class:`SwitchTransaction`), answered (switch_transaction's wording), and the automatic
mode's choice. Pure: times and the live parameters (``setting``) are passed in; the node turns
the steps into ActuationScheme messages and the answers into SetScheme responses.

A fault switch (the loop's, docs/nodes.md "A fault switch") is ratified: its scheme and sequence
in force, recorded BEST_EFFORT (no check held it back), a switch under way superseded. The motors'
health (``motor_health``) is followed: a scheme that actuates a failed joint is refused with the
reason, skipped by the automatic mode and marked in ``list_schemes``; a weak motor's peak is the
one the torque checks use. The thermal rotation (runtime/hold_rotation.py) looks at each
temperature report during a hold; the power-saving automatic mode yields to it meanwhile.

The same switcher runs a described pair (runtime/pair_switcher.py builds it): its schemes read by
the robot's parse, its census, CLIDM and automatic choice its own, no Table 2 and no thermal
rotation; :func:`suite_switcher` builds NAO's.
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
from nao_coop_dynamics.control.thermal_rotation import RotationSettings
from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.motor_heat import heat_coefficients
from nao_coop_dynamics.model.redundant import RedundantDynamics
from nao_coop_dynamics.model.suite import suite_dynamics, suite_redundant_dynamics
from nao_coop_dynamics.model.thermal_config import load_thermal_config
from nao_coop_dynamics.runtime.hold_rotation import NOTHING, HoldRotation, Look
from nao_coop_dynamics.runtime.motor_health import MotorHealthRecord
from nao_coop_dynamics.runtime.switch_inputs import SwitchInputs
from nao_coop_kinematics.actuation import ActuatedSet, parse_joint_set
from nao_coop_kinematics.analysis.census import admissibility
from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.model.robot_config import RobotConfig
from nao_coop_kinematics.runtime.admissible_schemes import AdmissibleSchemes, SchemeRow
from nao_coop_kinematics.schemes import JointSet, Scheme, SchemeError, SchemeTable

# the automatic mode's choice: (current, candidates, reference [(t, (q, qd, qdd))], margin, peak,
# threshold, max_motors) -> (the scheme to switch to or None, {current_eta, best_eta, saving})
Choose = Callable[..., tuple[JointSet | None, dict]]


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
            default_timeout, max_motors, auto, auto_dwell, auto_threshold; with ``rotation``:
            thermal_rotation, thermal_margin, thermal_hysteresis, thermal_dwell).
        rotation: the thermal rotation, or None (no thermal model).
        parse: a scheme's text (a request's, an announced mask, a listed row's) to its joint set,
            SchemeError (one line) otherwise; None: Table 2's (parse_joint_set, joint names read
            in requests only, as ever).
        choose: the automatic mode's choice (:data:`Choose`); None: NAO's (switching.auto_choice).
        why_inadmissible: the census' reason an inadmissible scheme is (said in the refusal); None:
            NAO's usual wording.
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
        rotation: HoldRotation | None = None,
        parse: Callable[[str], JointSet] | None = None,
        choose: Choose | None = None,
        why_inadmissible: Callable[[JointSet], str] | None = None,
    ):
        self.rotation, self.why_inadmissible = rotation, why_inadmissible
        self.parse = parse if parse is not None else lambda text: parse_joint_set(table, text, joint_names)
        self.read = parse if parse is not None else lambda text: parse_joint_set(table, text)  # announced masks
        self.choose = choose if choose is not None else self._table_choice
        self.table, self.joint_names, self.peak = table, joint_names, peak
        self.dynamics, self.redundant, self.census, self.setting = dynamics, redundant, census, setting
        if not is_admissible(active, census.admissible):
            raise ValueError(f"initial_scheme: {active} is inadmissible")
        self.active = self.previous = active
        self.inputs = SwitchInputs()
        self.hold_pose: np.ndarray | None = None  # the pose of the hold under way (_held_pose)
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
            self.parse,
            self.why_inadmissible,
        )

    def screen(self, requested: str, strictness: int, timeout: float) -> SwitchPlan:
        """A set_scheme request screened (switching.plan_switch): an answer now, or a switch to begin.
        A scheme that actuates a failed joint is refused first, with the reason."""
        try:
            scheme = self.parse(requested)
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
            scheme = self.read(mask)
        except SchemeError:
            return None
        step = self.transaction.ratify(sequence, now)
        self.active = self.previous = scheme
        self.fault_switches.append((sequence, scheme, Strictness.BEST_EFFORT))
        self.last_switch = now
        return step

    def scheme_rows(self, table: SchemeTable | None, distinct: bool, admissible_only: bool) -> list[SchemeRow]:
        """The list_schemes answer (Table 2's distinct schemes or all of them; a described pair's
        all, ``table`` None: runtime/pair_admissible_schemes.py); a scheme actuating a failed joint
        is marked in its reason, not dropped."""
        rows = self.census.rows(table, self.census.listed(table, distinct), admissible_only)
        return [row._replace(reason=self.list_reason(row.mask, row.reason)) for row in rows]

    def list_reason(self, mask: str, reason: str) -> str:
        """A list_schemes row's reason, with why it cannot be switched to when it actuates a failed joint."""
        failed = self.failed_reason(self.read(mask))
        return reason if failed is None else f"{reason}; {failed}" if reason else failed

    def ratified_line(self, mask: str, sequence: int) -> str:
        """The manager's WARN line on a fault switch it ratified."""
        lost = ", ".join(self.joint_names[j] for j in sorted(self.health.failed)) or "none reported yet"
        return f"fault switch to {mask} (sequence {sequence}) ratified, recorded BEST_EFFORT; failed motors: {lost}"

    def thermal_look(self, t: float, temperature: np.ndarray) -> Look:
        """A report of the motors' temperatures [deg C] at ``t`` [s]: the thermal rotation's look
        (runtime/hold_rotation.py) while ``thermal_rotation`` is on; a hold is the reference at rest."""
        s, rotation = self.setting, self.rotation
        if rotation is None or not s("thermal_rotation"):
            if rotation is not None:
                rotation.end_hold()
            return NOTHING
        if self.busy:
            return NOTHING
        held = self._held_pose()
        failed = self.health.failed
        schemes = [c for c in self.census.cooperative if not failed & set(c.joints)]
        settings = RotationSettings(s("thermal_margin"), s("thermal_hysteresis"), s("thermal_dwell"))
        peak = self.health.peak_torque
        return rotation.look(t, temperature, self.active, schemes, held, peak, settings, self.health.hot)

    def _held_pose(self) -> np.ndarray | None:
        """The pose held, or None while the reference moves. A hold ends only on a streamed sample
        that moves: a report that finds fewer than two samples buffered (the manager's batches of
        reference and joint_states come in their own order on a loaded machine) keeps the hold
        as last seen, or the rotation would start over at each such report and meet a motor's
        limit before its due switch."""
        if self.inputs.reference and not self.at_rest():
            self.hold_pose = None
        elif self.inputs.known:
            self.hold_pose = self.inputs.ahead()[0][0]
        return self.hold_pose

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
        if self.rotation is not None and self.rotation.holding:
            return None  # the thermal rotation is in charge of this hold
        if not auto_due(s("auto"), self.busy, now - self.last_switch, s("auto_dwell"), self.inputs.known):
            return None
        failed = self.health.failed
        choice, info = self.choose(
            self.active,
            [c for c in self.census.cooperative if not failed & set(c.joints)],
            list(self.inputs.reference),
            s("singularity_margin"),
            self.health.peak_torque,
            s("auto_threshold"),
            s("max_motors"),
        )
        return None if choice is None or failed & set(choice.joints) else (choice, info)

    def _table_choice(self, current, candidates, reference, margin, peak, threshold, max_motors):
        """NAO's automatic choice (switching.auto_choice), as :data:`Choose`."""
        args = (self.dynamics, self.redundant, current, candidates, self.census.admissible, reference)
        return auto_choice(*args, margin, peak, threshold, max_motors)


def suite_switcher(
    config: RobotConfig, table: SchemeTable, values, active: Scheme | ActuatedSet, setting: Callable[[str], object]
) -> SchemeSwitcher:
    """The suite's switcher as the scheme manager's parameters say.

    Args:
        config, table: the robot and Table 2.
        values: the manager's parameters at start (grasp_nao, object_mass, object_sides,
            model_armature, census_samples, thermal_file: "" for the robot's own).
        active: the scheme at start; setting: the live parameters (see :class:`SchemeSwitcher`).
    """
    grasp, mass, sides = values.grasp_nao, values.object_mass, values.object_sides
    dynamics = suite_dynamics(config, grasp, mass, sides, values.model_armature)
    redundant = suite_redundant_dynamics(config, grasp, mass, sides, dynamics)
    verdicts = admissibility(build_model(config), config.lower_mdh, config.upper_mdh, values.census_samples)
    thermal = load_thermal_config(values.thermal_file or None).joint_model()
    rotation = HoldRotation(thermal, heat_coefficients(config.motors), dynamics)
    census = AdmissibleSchemes(verdicts)
    args = (table, config.joint_names, config.peak_torque, dynamics, redundant, census)
    return SchemeSwitcher(*args, active, setting, rotation)
