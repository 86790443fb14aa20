"""Every closure branch of a described pair for given actuated joints: the passive joints by
closure from many deterministic starts, deduplicated (analysis/branches.py for NAO).

Each start is the warm start (the given configuration), then the points of an unscrambled
Halton sequence over the dependent joints' limits: the same starts on every run. Every solve
that closes the described loop (pair_closure.PairClosure) is kept once; a joint out of its
limits is moved by whole turns into them where that is possible (the same pose).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.stats import qmc

from nao_coop_kinematics.analysis.pair_status import PairStatus, pair_status
from nao_coop_kinematics.closure.pair_closure import PairClosure, PairClosureStatus
from nao_coop_kinematics.model.arm_pair import ArmPair

MIN_STARTS = 32
SAME_BRANCH = 1e-6  # rad: two solutions closer than this (every joint, modulo 2 pi) are one
ITERATIONS = 100


@dataclass(frozen=True)
class PairBranch:
    q: np.ndarray  # all joints [rad], description order
    residual: float  # the closure error's norm [m, rad]
    status: PairStatus  # the actuated set's status there (margins, kind)
    in_range: bool  # every joint within its limits


def _turns_into_range(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Each joint out of its limits moved by the whole turns that bring it nearest the middle of
    its range, when that lands within the limits (the same pose)."""
    out = q.copy()
    for j in range(len(q)):
        if lower[j] <= q[j] <= upper[j]:
            continue
        shifted = q[j] + 2.0 * np.pi * np.round((0.5 * (lower[j] + upper[j]) - q[j]) / (2.0 * np.pi))
        if lower[j] <= shifted <= upper[j]:
            out[j] = shifted
    return out


def _same(a: np.ndarray, b: np.ndarray, tol: float) -> bool:
    difference = np.pi - np.mod(np.pi - (a - b), 2.0 * np.pi)
    return bool(np.max(np.abs(difference)) < tol)


def pair_starts(pair: ArmPair, actuated: tuple[int, ...], warm: np.ndarray, count: int) -> np.ndarray:
    """The deterministic starts: ``warm``, then a Halton sequence over the dependent joints' limits."""
    dependent = [j for j in range(pair.n) if j not in actuated]
    out = np.tile(np.asarray(warm, dtype=float), (count, 1))
    if dependent and count > 1:
        points = qmc.Halton(d=len(dependent), scramble=False).random(count)[1:]  # [0] is the corner
        low, high = pair.lower[dependent], pair.upper[dependent]
        out[1:, dependent] = low + points * (high - low)
    return out


def pair_branches(
    pair: ArmPair,
    actuated: tuple[int, ...],
    q_actuated: np.ndarray,
    m: int,
    warm: np.ndarray | None = None,
    count: int = MIN_STARTS,
) -> list[PairBranch]:
    """The closure branches found for the actuated joints at ``q_actuated``.

    Args:
        pair: the arms, with the described object.
        actuated: the actuated joints (sorted indices, description order): m of them.
        q_actuated: their values [rad], in that order.
        m: the generic mobility (the statuses' margins).
        warm: the first start (default: the initial configuration).
        count: the number of starts, at least ``MIN_STARTS``.

    Returns:
        The distinct branches, the largest margin first.

    Raises:
        ValueError: fewer than MIN_STARTS starts, or not m actuated joints.
    """
    if len(actuated) != m:
        raise ValueError(f"{len(actuated)} actuated joints: the closure takes exactly m = {m}")
    if count < MIN_STARTS:
        raise ValueError(f"at least {MIN_STARTS} starts, got {count}")
    closure = PairClosure(pair)
    found: list[PairBranch] = []
    warm = pair.q_initial if warm is None else warm
    for start in pair_starts(pair, actuated, warm, count):
        result = closure.solve(actuated, np.asarray(q_actuated, dtype=float), start, iterations=ITERATIONS)
        if result.status != PairClosureStatus.OK:
            continue
        q = _turns_into_range(result.q, pair.lower, pair.upper)
        if any(_same(q, b.q, SAME_BRANCH) for b in found):
            continue
        inside = bool(np.all((q >= pair.lower - 1e-12) & (q <= pair.upper + 1e-12)))
        found.append(PairBranch(q, result.residual, pair_status(pair, q, actuated, m), inside))

    def largest_margin_first(branch: PairBranch) -> float:
        return -branch.status.margin if math.isfinite(branch.status.margin) else math.inf

    return sorted(found, key=largest_margin_first)
