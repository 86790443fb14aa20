"""Crossing a goal that the active scheme cannot follow: the search for another admissible
cooperative scheme that can, planned with the same checks, and switched to through the scheme
manager before the goal starts. Pure (the planner, the clock and the manager's answers are
passed in): :meth:`CrossingSearch.start` and :meth:`CrossingSearch.answered` say what to do next."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np

from nao_coop_kinematics.planning.reference import PlanningError, ReferencePath
from nao_coop_kinematics.schemes import Scheme


def crossing_candidates(cooperative: Iterable[Scheme], active: Scheme, given: Iterable[int]) -> list[Scheme]:
    """The schemes a goal could be crossed under, the least change first.

    Args:
        cooperative: the admissible cooperative schemes.
        active: the scheme in force.
        given: the joints the goal gives: a candidate's actuated joints must be among them.

    Returns:
        The candidates, most actuated joints shared with ``active`` first, then by mask.
    """
    given = set(given)
    return sorted(
        (s for s in cooperative if s != active and set(s.actuated) <= given),
        key=lambda s: (-len(set(s.actuated) & set(active.actuated)), s.mask),
    )


class Crossing(StrEnum):
    """What the search says to do next."""

    REQUEST = "request"  # ask the scheme manager for ``scheme`` (STRICT, at once)
    REFUSED = "refused"  # no candidate left: the goal is refused (``message``: failure())
    ACCEPTED = "accepted"  # switched: ``path`` follows the timeline (``message``: the manager's)
    SUPERSEDED = "superseded"  # switched, but another goal came first meanwhile: dropped


@dataclass(frozen=True)
class CrossingStep:
    """One step of the search: what to do, with which scheme and path, and why."""

    action: Crossing
    scheme: Scheme | None = None
    path: ReferencePath | None = None
    message: str = ""


@dataclass
class CrossingSearch:
    """One goal's search, candidate by candidate; a refused switch moves on to the next.

    ``version`` and ``q_from`` identify the timeline the goal was planned on: a plan is
    dropped when another goal came first meanwhile.
    """

    candidates: list[Scheme]
    goal: np.ndarray  # (10,) MDH angles
    duration: float
    reason: str  # why the active scheme cannot follow it
    q_from: np.ndarray
    version: int
    deadline: float  # on the clock passed to next_plan
    refusals: list[str] = field(default_factory=list)

    def next_plan(
        self, plan: Callable[[Scheme], ReferencePath], now: Callable[[], float]
    ) -> tuple[Scheme, ReferencePath] | None:
        """The next candidate that plans, or None when none is left or the time is up (each
        refusal gives half a second more)."""
        while self.candidates and now() <= self.deadline + 0.5 * len(self.refusals):
            scheme, self.candidates = self.candidates[0], self.candidates[1:]
            try:
                return scheme, plan(scheme)
            except PlanningError:
                continue
        return None

    def refuse(self, scheme: Scheme, message: str) -> None:
        """The scheme manager refused the switch to ``scheme``."""
        self.refusals.append(f"{scheme}: {message}")

    def start(
        self, plan: Callable[[Scheme], ReferencePath], now: Callable[[], float], manager_ready: bool
    ) -> CrossingStep:
        """The next switch to request: the next candidate that plans (:meth:`next_plan`), or
        REFUSED when none is left, the time is up or no scheme manager answers."""
        found = self.next_plan(plan, now)
        if found is not None and not manager_ready:
            self.refusals.append("no scheme manager")
            found = None
        if found is None:
            return CrossingStep(Crossing.REFUSED, message=self.failure())
        return CrossingStep(Crossing.REQUEST, *found)

    def answered(
        self, request: CrossingStep, ok: bool, message: str, version: int, q_end: np.ndarray
    ) -> CrossingStep | None:
        """The scheme manager's answer to ``request``; ``version`` and ``q_end``: the timeline's now.

        Returns:
            ACCEPTED, or SUPERSEDED when the timeline changed meanwhile; None after a refusal
            (recorded): the search goes on with :meth:`start`.
        """
        if not ok:
            self.refuse(request.scheme, message)
            return None
        if version != self.version or not np.array_equal(q_end, self.q_from):
            return CrossingStep(Crossing.SUPERSEDED, request.scheme, message=message)
        return CrossingStep(Crossing.ACCEPTED, request.scheme, request.path, message)

    def failure(self) -> str:
        """Why the goal is refused after all."""
        refused = f" (switches refused: {'; '.join(self.refusals)})" if self.refusals else ""
        return f"joint_trajectory refused: {self.reason}; no other admissible scheme takes it{refused}"
