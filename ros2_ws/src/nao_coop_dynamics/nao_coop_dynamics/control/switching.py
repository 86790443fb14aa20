"""The checks of a scheme switch (the scheme manager's), pure.

A switch needs: the scheme admissible (always); the scheme regular (a finite torque exists)
at the measured configuration and everywhere on the reference it would have to follow
(always: BEST_EFFORT never switches into a singularity); the measured configuration far
enough from a singularity of the new scheme (unit-free sigma of J_s,dep at least
``margin``); the predicted torques of the new scheme over the remaining reference within the
peak torque. STRICT refuses when any check fails; BEST_EFFORT turns the last two into
warnings.

Redundant schemes (5 to 10 actuated joints, :class:`actuation.ActuatedSet`) go through the same
checks: admissible when they contain an admissible 4-joint scheme (rank(N_A) = 4, the
actuation census); the singularity margin is the smallest singular value of N_A, N an
orthonormal basis of the admissible motions (unit-free: the cosine of the largest angle between
an admissible motion and the actuated joints' space); the torques are the least-power
distribution within the peak torques (:mod:`redundant`), a sample no torques within the
peaks can serve counting as over the peak. A request with more joints than ``max_motors``
is refused before anything else is checked.

A described pair (runtime/suite_robot.DescribedRobot) goes through the same screening: its
requests read by its own parse (``SwitchContext.parse``), its schemes admissible when they are
among the census' (analysis/pair_census.py), its CLIDM any dynamics with NAO's ``inverse``
(control/pair_switch_dynamics.py), whose margin is the smallest singular value of N_A.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from enum import IntEnum

import numpy as np

from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.redundant import DistributionSettings, RedundantDynamics, is_infeasible
from nao_coop_kinematics.actuation import (
    ActuatedSet,
    actuated_sigma,
    contained_admissible,
    motion_basis,
    motor_count,
    parse_joint_set,
)
from nao_coop_kinematics.schemes import JointSet, Scheme, SchemeError, SchemeTable


class Strictness(IntEnum):
    """How a switch is checked; the values are SetScheme.srv's constants."""

    DEFAULT = 0  # the node's default_strictness
    BEST_EFFORT = 1
    STRICT = 2


BEST_EFFORT, STRICT = Strictness.BEST_EFFORT, Strictness.STRICT


@dataclass
class SwitchCheck:
    failures: list[str] = field(default_factory=list)  # refuse under STRICT (admissibility: always)
    warnings: list[str] = field(default_factory=list)
    fatal: list[str] = field(default_factory=list)
    sigma: float = float("nan")
    torque_ratio: float = float("nan")

    def refused(self, strictness: int) -> bool:
        return bool(self.fatal) or (strictness == STRICT and bool(self.failures))

    def message(self, strictness: int) -> str:
        if self.refused(strictness):
            return "refused: " + "; ".join(self.fatal + self.failures)
        return "; ".join(f"warning: {w}" for w in self.failures + self.warnings)


def inadmissible_message(scheme: JointSet, reason: str = "") -> str:
    """Why a switch to ``scheme`` is refused; ``reason``: the census' words for the motion it leaves
    free (given for a described pair), empty for NAO's usual wording."""
    if reason:
        return f"{scheme} is inadmissible: {reason}, the object would not be controllable"
    if isinstance(scheme, ActuatedSet):
        return (
            f"{scheme} is inadmissible: it contains no admissible 4-joint scheme (rank(N_A) < 4), "
            f"the object would not be controllable"
        )
    return f"{scheme} is inadmissible: the object would not be controllable"


def too_many_motors_message(scheme: Scheme | ActuatedSet, max_motors: int) -> str:
    return (
        f"{scheme} actuates {motor_count(scheme)} joints, more than the scheme manager's "
        f"max_motors parameter ({max_motors}) allows"
    )


def is_admissible(scheme: JointSet, admissible: set) -> bool:
    """A scheme of the census' admissible set (NAO's 4-joint ones, or a described pair's
    m-joint ones), or a NAO set of more joints containing one."""
    if scheme in admissible:
        return True
    return isinstance(scheme, ActuatedSet) and bool(contained_admissible(scheme, admissible))


def check_redundant_switch(
    dynamics: RedundantDynamics,
    actuated: ActuatedSet,
    q_measured: np.ndarray,
    reference: list[tuple[np.ndarray, np.ndarray, np.ndarray]],
    margin: float,
    peak: np.ndarray,
) -> SwitchCheck:
    """:func:`check_switch` for 5 to 10 motors: sigma of N_A, the bounded distribution's torques."""
    check = SwitchCheck()
    check.sigma = actuated_sigma(motion_basis(dynamics.chain.constraint_jacobian(q_measured)), actuated.actuated)
    if check.sigma < margin:
        check.failures.append(
            f"the measured configuration is {check.sigma:.3g} from a singularity of {actuated} "
            f"(smallest singular value of N_A; margin {margin:.3g}, short by {margin - check.sigma:.3g})"
        )
    worst, infeasible = 0.0, 0
    at_rest = (q_measured, np.zeros_like(q_measured), np.zeros_like(q_measured))
    bounded = DistributionSettings(peak=peak)
    for k, (q, qd, qdd) in enumerate([at_rest, *reference]):
        result = dynamics.inverse(q, qd, qdd, actuated, bounded)
        if result.status == "singular":
            where = "at the measured configuration" if k == 0 else f"at sample {k} of the reference ahead"
            check.fatal.append(
                f"{actuated} is singular {where} (sigma of N_A {result.min_sigma:.1e}): no finite torque exists there"
            )
            check.torque_ratio = np.inf
            return check
        infeasible += is_infeasible(result)
        worst = max(worst, float(np.max(np.abs(result.tau[actuated.actuated]) / peak[actuated.actuated])))
    check.torque_ratio = worst
    if worst > 1.0:
        check.failures.append(
            f"holding the pose and the remaining reference need {worst:.2f} x the peak torque under {actuated} "
            f"(over by {100 * (worst - 1):.0f} %; {infeasible} samples no torques within the peaks can serve)"
        )
    return check


def check_switch(
    dynamics: ClosedLoopDynamics,
    scheme: Scheme | ActuatedSet,
    admissible: set[Scheme],
    q_measured: np.ndarray,
    reference: list[tuple[np.ndarray, np.ndarray, np.ndarray]],
    margin: float,
    peak: np.ndarray,
    redundant: RedundantDynamics | None = None,
) -> SwitchCheck:
    """The checks of a switch to ``scheme`` (the module's list).

    Args:
        dynamics: the CLIDM: NAO's (:class:`ClosedLoopDynamics`) or any with its ``inverse(q, qd,
            qdd, scheme)`` giving ``tau``, ``status`` and ``min_sigma``, the unit-free margin
            (control/pair_switch_dynamics.py for a described pair).
        scheme, admissible: the scheme asked for and the census' admissible ones.
        q_measured, reference: the measured configuration and the (q, qd, qdd) ahead.
        margin, peak: the least sigma at the measured configuration, the peak torques [N m].
        redundant: the generalized CLIDM of the same model, for a NAO set of more than 4 joints.
    """
    check = SwitchCheck()
    if not is_admissible(scheme, admissible):
        check.fatal.append(inadmissible_message(scheme))
        return check
    if isinstance(scheme, ActuatedSet):
        if redundant is None:
            raise ValueError(f"checking a switch to {scheme} ({scheme.k} motors) needs the redundant dynamics")
        return check_redundant_switch(redundant, scheme, q_measured, reference, margin, peak)
    # the pose it is switched at, held, and the remaining reference (which may be empty); the
    # hold's solve gives the margin there (NAO's: the sigma of J_s,dep at q_measured)
    at_rest = (q_measured, np.zeros_like(q_measured), np.zeros_like(q_measured))
    held = dynamics.inverse(*at_rest, scheme)
    check.sigma = float(held.min_sigma)
    if check.sigma < margin:
        check.failures.append(
            f"the measured configuration is {check.sigma:.3g} from a singularity of {scheme} "
            f"(margin {margin:.3g}, short by {margin - check.sigma:.3g})"
        )
    worst = 0.0
    for k, (q, qd, qdd) in enumerate([at_rest, *reference]):
        result = held if k == 0 else dynamics.inverse(q, qd, qdd, scheme)
        if result.status == "singular":
            where = "at the measured configuration" if k == 0 else f"at sample {k} of the reference ahead"
            check.fatal.append(
                f"{scheme} is singular {where} (sigma {result.min_sigma:.1e}): no finite torque exists there"
            )
            check.torque_ratio = np.inf
            return check
        worst = max(worst, float(np.max(np.abs(result.tau) / peak)))
    check.torque_ratio = worst
    if worst > 1.0:
        check.failures.append(
            f"holding the pose and the remaining reference need {worst:.2f} x the peak torque "
            f"under {scheme} "
            f"(over by {100 * (worst - 1):.0f} %)"
        )
    return check


@dataclass(frozen=True)
class SwitchPlan:
    """What a set_scheme request leads to: an answer at once (``answer``: ok, message), or a
    switch to ``scheme`` within ``timeout`` seconds, whose checks passed (``check``)."""

    answer: tuple[bool, str] | None
    scheme: Scheme | ActuatedSet | None = None
    strictness: Strictness = Strictness.STRICT
    timeout: float = 0.0
    check: SwitchCheck | None = None

    def success_message(self, waited: float, paper_number: int) -> str:
        """The answer once the driver applied the scheme after ``waited`` seconds (paper_number 0:
        a redundant scheme, which Table 2 does not number)."""
        warnings = self.check.message(self.strictness) if self.check else ""
        name = f"no. {paper_number}" if paper_number else f"{motor_count(self.scheme)} motors"
        return f"switched to {self.scheme} ({name}) in {waited * 1e3:.1f} ms" + (f"; {warnings}" if warnings else "")


@dataclass(frozen=True)
class SwitchContext:
    """What the scheme manager knows when a request comes."""

    table: SchemeTable
    joint_names: Sequence[str]
    active: Scheme | ActuatedSet
    admissible: set[Scheme]
    busy: bool
    q_measured: np.ndarray | None
    reference: list[tuple[np.ndarray, np.ndarray, np.ndarray]]  # (q, qd, qdd) ahead, MDH
    margin: float
    peak: np.ndarray
    default_strictness: int
    default_timeout: float
    max_motors: int = 4  # the most actuated joints a request may name
    redundant: RedundantDynamics | None = None  # the generalized CLIDM, for more than 4 motors
    # a request's text to its joint set (SchemeError, one line); None: Table 2's, with joint_names
    parse: Callable[[str], JointSet] | None = None
    why_inadmissible: Callable[[JointSet], str] | None = None  # the census' reason; None: not said


def plan_switch(
    text: str, strictness: int, timeout: float, context: SwitchContext, dynamics: ClosedLoopDynamics
) -> SwitchPlan:
    """Screen a set_scheme request, cheapest and measurement-free checks first.

    Args:
        text: the requested scheme (mask, Table 2 number or joint names; 4 to 10 joints; a
            described pair's as its parse reads it).
        strictness: the request's (0: the default).
        timeout: the request's, s (0: the default; negative is refused).
        context: what the manager knows.
        dynamics: the CLIDM of the suite's grasped model (or a described pair's: :func:`check_switch`).

    Returns:
        The plan: an answer now, or the scheme to switch to.
    """
    strictness = strictness or context.default_strictness
    if strictness not in (Strictness.BEST_EFFORT, Strictness.STRICT):
        return SwitchPlan((False, f"refused: strictness {strictness} is not 0, 1 (BEST_EFFORT) or 2 (STRICT)"))
    if not timeout >= 0:
        return SwitchPlan((False, f"refused: negative timeout {timeout:g} s"))
    try:
        if context.parse is not None:
            scheme = context.parse(text)
        else:
            scheme = parse_joint_set(context.table, text, context.joint_names)
    except SchemeError as error:
        return SwitchPlan((False, f"refused: {error}"))
    if motor_count(scheme) > context.max_motors:
        return SwitchPlan((False, f"refused: {too_many_motors_message(scheme, context.max_motors)}"))
    if scheme == context.active:
        return SwitchPlan((True, f"{scheme} is already active"))
    if not is_admissible(scheme, context.admissible):  # known without any measurement: say so first
        reason = context.why_inadmissible(scheme) if context.why_inadmissible is not None else ""
        return SwitchPlan((False, f"refused: {inadmissible_message(scheme, reason)}"))
    if context.busy:
        return SwitchPlan((False, "refused: another switch is in progress"))
    if context.q_measured is None:
        return SwitchPlan((False, "refused: no joint_states received yet"))
    if isinstance(scheme, ActuatedSet) and context.redundant is None:
        return SwitchPlan((False, f"refused: {scheme} has {scheme.k} motors and no redundant dynamics is set up"))
    check = check_switch(
        dynamics,
        scheme,
        context.admissible,
        context.q_measured,
        context.reference,
        context.margin,
        context.peak,
        context.redundant,
    )
    strictness = Strictness(strictness)
    if check.refused(strictness):
        return SwitchPlan((False, check.message(strictness)), scheme, strictness, check=check)
    return SwitchPlan(None, scheme, strictness, timeout or context.default_timeout, check)


def scheme_torques(
    dynamics: ClosedLoopDynamics,
    scheme: Scheme | ActuatedSet,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    redundant: RedundantDynamics | None = None,
    peak: np.ndarray | None = None,
) -> tuple[np.ndarray, str, float]:
    """(tau, status, sigma) of a closed state under any scheme: the CLIDM for 4 joints, the
    least-power distribution (within ``peak`` when given) for more."""
    if isinstance(scheme, ActuatedSet):
        if redundant is None:
            raise ValueError(f"the torques of {scheme} ({scheme.k} motors) need the redundant dynamics")
        result = redundant.inverse(q, qd, qdd, scheme, DistributionSettings(peak=peak))
        return result.tau, result.status, result.min_sigma
    result = dynamics.inverse(q, qd, qdd, scheme)
    return result.tau, result.status, result.min_sigma


def predicted_eta(
    dynamics: ClosedLoopDynamics,
    scheme: Scheme | ActuatedSet,
    reference: list[tuple[float, tuple[np.ndarray, np.ndarray, np.ndarray]]],
    redundant: RedundantDynamics | None = None,
    peak: np.ndarray | None = None,
) -> tuple[float, float, float]:
    """(eta, smallest sigma, largest |tau| / peak) of ``scheme`` over a reference
    [(t, (q, qd, qdd))]: eq. 48 by the trapezoidal rule; inf when the scheme is singular
    somewhere on it (the ratio is NaN without ``peak``)."""
    if len(reference) < 2:
        return float("nan"), float("nan"), float("nan")
    squares, times, sigma, ratio = [], [], np.inf, 0.0
    for t, (q, qd, qdd) in reference:
        tau, status, min_sigma = scheme_torques(dynamics, scheme, q, qd, qdd, redundant, peak)
        if status == "singular":
            return float("inf"), 0.0, float("inf")
        squares.append(float(tau @ tau))
        times.append(t)
        sigma = min(sigma, min_sigma)
        ratio = max(ratio, float(np.max(np.abs(tau) / peak))) if peak is not None else float("nan")
    return float(np.trapezoid(squares, times)), float(sigma), ratio


def best_scheme(
    dynamics: ClosedLoopDynamics,
    current: Scheme | ActuatedSet,
    candidates: list[Scheme | ActuatedSet],
    reference: list[tuple[float, tuple]],
    margin: float,
    peak: np.ndarray,
    threshold: float,
    redundant: RedundantDynamics | None = None,
) -> tuple[Scheme | ActuatedSet | None, dict]:
    """The automatic mode's choice: the candidate with the lowest predicted eta over the
    reference, if it saves more than ``threshold`` (a fraction) against the current scheme,
    never comes nearer a singularity than ``margin`` and stays within the peak torque.
    Candidates of more than 4 joints (``redundant`` needed) are predicted with the least-power
    distribution within the peak torques; their margin is the smallest singular value of N_A."""
    current_eta, _, _ = predicted_eta(dynamics, current, reference, redundant, peak)
    best, best_eta = None, current_eta
    for scheme in candidates:
        if scheme == current:
            continue
        eta, sigma, ratio = predicted_eta(dynamics, scheme, reference, redundant, peak)
        if not np.isfinite(eta) or sigma < margin or eta >= best_eta or ratio > 1.0:
            continue
        best, best_eta = scheme, eta
    saving = 1.0 - best_eta / current_eta if best is not None and current_eta > 0 else 0.0
    info = {"current_eta": current_eta, "best_eta": best_eta, "saving": saving}
    return (best if best is not None and saving > threshold else None), info


def best_grown_scheme(
    dynamics: ClosedLoopDynamics,
    redundant: RedundantDynamics,
    current: Scheme | ActuatedSet,
    candidates: list[Scheme],
    admissible: set[Scheme],
    reference: list[tuple[float, tuple]],
    margin: float,
    peak: np.ndarray,
    threshold: float,
    max_motors: int,
) -> tuple[Scheme | ActuatedSet | None, dict]:
    """The automatic mode's choice with up to ``max_motors`` motors, grown greedily.

    Every 4-joint candidate is predicted (as :func:`best_scheme` does); from the best one, one
    motor at a time is added, the admissible cooperative extension predicted lowest, up to
    ``max_motors`` joints (each step tries at most 6 sets instead of the C(10, k) of a full
    search: about 1.5 s per step for k = 5 over 10 samples, too slow for the automatic mode's
    period). The choice is the lowest predicted eta met on the way, under the same conditions
    (margin, peak torque) and when it saves more than ``threshold`` against the current scheme.
    """
    current_eta, _, _ = predicted_eta(dynamics, current, reference, redundant, peak)
    best, best_eta = None, np.inf

    def feasible_eta(scheme) -> float:
        eta, sigma, ratio = predicted_eta(dynamics, scheme, reference, redundant, peak)
        return eta if np.isfinite(eta) and sigma >= margin and ratio <= 1.0 else np.inf

    for scheme in candidates:
        eta = feasible_eta(scheme)
        if eta < best_eta:
            best, best_eta = scheme, eta
    seed = best
    while seed is not None and motor_count(seed) < max_motors:
        grown = [ActuatedSet(tuple(sorted({*seed.joints, j}))) for j in range(10) if j not in seed.joints]
        scored = [(feasible_eta(s), s) for s in grown if s.cooperative and is_admissible(s, admissible)]
        scored = [(eta, s) for eta, s in scored if np.isfinite(eta)]
        if not scored:
            break
        eta, seed = min(scored)
        if eta < best_eta:
            best, best_eta = seed, eta
    if best == current or best is None:
        return None, {"current_eta": current_eta, "best_eta": current_eta, "saving": 0.0}
    saving = 1.0 - best_eta / current_eta if current_eta > 0 else 0.0
    info = {"current_eta": current_eta, "best_eta": best_eta, "saving": saving}
    return (best if saving > threshold else None), info


def auto_due(enabled: bool, busy: bool, since_switch: float, dwell: float, known: bool) -> bool:
    """Whether the automatic mode looks for a better scheme now.

    Args:
        enabled: the mode is on (``auto``).
        busy: a switch is under way.
        since_switch: seconds since the last automatic switch ended.
        dwell: the least time between two (``auto_dwell``) [s].
        known: a measured state and a reference ahead (two samples at least) are known.
    """
    return enabled and not busy and since_switch >= dwell and known


def auto_choice(
    dynamics: ClosedLoopDynamics,
    redundant: RedundantDynamics | None,
    current: Scheme | ActuatedSet,
    candidates: list[Scheme],
    admissible: set[Scheme],
    reference: list[tuple[float, tuple]],
    margin: float,
    peak: np.ndarray,
    threshold: float,
    max_motors: int,
) -> tuple[Scheme | ActuatedSet | None, dict]:
    """The automatic mode's choice: :func:`best_scheme` over the 4-joint candidates, or with
    ``max_motors`` above 4 :func:`best_grown_scheme` (redundant sets grown from the best 4-joint one)."""
    common = (reference, margin, peak, threshold)
    if max_motors == 4:
        return best_scheme(dynamics, current, candidates, *common, redundant)
    return best_grown_scheme(dynamics, redundant, current, candidates, admissible, *common, max_motors)


def auto_report(current: Scheme | ActuatedSet, choice: Scheme | ActuatedSet, info: dict, answer: str) -> str:
    """The automatic mode's log line once the switch to ``choice`` was answered with ``answer``."""
    return (
        f"auto: {current} -> {choice} (predicted eta {info['current_eta']:.3g} -> "
        f"{info['best_eta']:.3g}, saving {100 * info['saving']:.0f} %): {answer}"
    )
