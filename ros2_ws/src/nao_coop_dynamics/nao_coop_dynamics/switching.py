"""The checks of a scheme switch (the scheme manager's), pure.

A switch needs: the scheme admissible (always); the scheme regular (a finite torque exists)
at the measured configuration and everywhere on the reference it would have to follow
(always: BEST_EFFORT never switches into a singularity); the measured configuration far
enough from a singularity of the new scheme (unit-free sigma of J_s,dep at least
``margin``); the predicted torques of the new scheme over the remaining reference within the
peak torque. STRICT refuses when any check fails; BEST_EFFORT turns the last two into
warnings.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import IntEnum

import numpy as np

from nao_coop_kinematics.closure import dependent_sigma
from nao_coop_kinematics.schemes import Scheme, SchemeError, SchemeTable

from .clidm import ClosedLoopDynamics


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


def inadmissible_message(scheme: Scheme) -> str:
    return f"{scheme} is inadmissible: the object would not be controllable"


def check_switch(
    dynamics: ClosedLoopDynamics,
    scheme: Scheme,
    admissible: set[Scheme],
    q_measured: np.ndarray,
    reference: list[tuple[np.ndarray, np.ndarray, np.ndarray]],
    margin: float,
    peak: np.ndarray,
) -> SwitchCheck:
    check = SwitchCheck()
    if scheme not in admissible:
        check.fatal.append(inadmissible_message(scheme))
        return check
    check.sigma = dependent_sigma(dynamics.chain.constraint_jacobian(q_measured), scheme.dependent)
    if check.sigma < margin:
        check.failures.append(
            f"the measured configuration is {check.sigma:.3g} from a singularity of {scheme} "
            f"(margin {margin:.3g}, short by {margin - check.sigma:.3g})"
        )
    worst = 0.0
    # the pose it is switched at, held, and the remaining reference (which may be empty)
    at_rest = (q_measured, np.zeros_like(q_measured), np.zeros_like(q_measured))
    for k, (q, qd, qdd) in enumerate([at_rest, *reference]):
        result = dynamics.inverse(q, qd, qdd, scheme)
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
    scheme: Scheme | None = None
    strictness: Strictness = Strictness.STRICT
    timeout: float = 0.0
    check: SwitchCheck | None = None

    def success_message(self, waited: float, paper_number: int) -> str:
        """The answer once the driver applied the scheme after ``waited`` seconds."""
        warnings = self.check.message(self.strictness) if self.check else ""
        return f"switched to {self.scheme} (no. {paper_number}) in {waited * 1e3:.1f} ms" + (
            f"; {warnings}" if warnings else ""
        )


@dataclass(frozen=True)
class SwitchContext:
    """What the scheme manager knows when a request comes."""

    table: SchemeTable
    joint_names: Sequence[str]
    active: Scheme
    admissible: set[Scheme]
    busy: bool
    q_measured: np.ndarray | None
    reference: list[tuple[np.ndarray, np.ndarray, np.ndarray]]  # (q, qd, qdd) ahead, MDH
    margin: float
    peak: np.ndarray
    default_strictness: int
    default_timeout: float


def plan_switch(
    text: str, strictness: int, timeout: float, context: SwitchContext, dynamics: ClosedLoopDynamics
) -> SwitchPlan:
    """Screen a set_scheme request, cheapest and measurement-free checks first.

    Args:
        text: the requested scheme (mask, Table 2 number or joint names).
        strictness: the request's (0: the default).
        timeout: the request's, s (0: the default; negative is refused).
        context: what the manager knows.
        dynamics: the CLIDM of the suite's grasped model.

    Returns:
        The plan: an answer now, or the scheme to switch to.
    """
    strictness = strictness or context.default_strictness
    if strictness not in (Strictness.BEST_EFFORT, Strictness.STRICT):
        return SwitchPlan((False, f"refused: strictness {strictness} is not 0, 1 (BEST_EFFORT) or 2 (STRICT)"))
    if not timeout >= 0:
        return SwitchPlan((False, f"refused: negative timeout {timeout:g} s"))
    try:
        scheme = context.table.parse(text, context.joint_names)
    except SchemeError as error:
        return SwitchPlan((False, f"refused: {error}"))
    if scheme == context.active:
        return SwitchPlan((True, f"{scheme} is already active"))
    if scheme not in context.admissible:  # known without any measurement: say so first
        return SwitchPlan((False, f"refused: {inadmissible_message(scheme)}"))
    if context.busy:
        return SwitchPlan((False, "refused: another switch is in progress"))
    if context.q_measured is None:
        return SwitchPlan((False, "refused: no joint_states received yet"))
    check = check_switch(
        dynamics, scheme, context.admissible, context.q_measured, context.reference, context.margin, context.peak
    )
    strictness = Strictness(strictness)
    if check.refused(strictness):
        return SwitchPlan((False, check.message(strictness)), scheme, strictness, check=check)
    return SwitchPlan(None, scheme, strictness, timeout or context.default_timeout, check)


def predicted_eta(
    dynamics: ClosedLoopDynamics,
    scheme: Scheme,
    reference: list[tuple[float, tuple[np.ndarray, np.ndarray, np.ndarray]]],
) -> tuple[float, float]:
    """(eta, smallest sigma) of ``scheme`` over a reference [(t, (q, qd, qdd))]: eq. 48 by the
    trapezoidal rule; inf when the scheme is singular somewhere on it."""
    if len(reference) < 2:
        return float("nan"), float("nan")
    squares, times, sigma = [], [], np.inf
    for t, (q, qd, qdd) in reference:
        result = dynamics.inverse(q, qd, qdd, scheme)
        if result.status == "singular":
            return float("inf"), 0.0
        squares.append(float(result.tau @ result.tau))
        times.append(t)
        sigma = min(sigma, result.min_sigma)
    return float(np.trapezoid(squares, times)), float(sigma)


def best_scheme(
    dynamics: ClosedLoopDynamics,
    current: Scheme,
    candidates: list[Scheme],
    reference: list[tuple[float, tuple]],
    margin: float,
    peak: np.ndarray,
    threshold: float,
) -> tuple[Scheme | None, dict]:
    """The automatic mode's choice: the candidate with the lowest predicted eta over the
    reference, if it saves more than ``threshold`` (a fraction) against the current scheme,
    never comes nearer a singularity than ``margin`` and stays within the peak torque."""
    current_eta, _ = predicted_eta(dynamics, current, reference)
    best, best_eta = None, current_eta
    for scheme in candidates:
        if scheme == current:
            continue
        eta, sigma = predicted_eta(dynamics, scheme, reference)
        if not np.isfinite(eta) or sigma < margin or eta >= best_eta:
            continue
        if any(np.max(np.abs(dynamics.inverse(q, qd, qdd, scheme).tau) / peak) > 1.0 for _, (q, qd, qdd) in reference):
            continue
        best, best_eta = scheme, eta
    saving = 1.0 - best_eta / current_eta if best is not None and current_eta > 0 else 0.0
    info = {"current_eta": current_eta, "best_eta": best_eta, "saving": saving}
    return (best if best is not None and saving > threshold else None), info
