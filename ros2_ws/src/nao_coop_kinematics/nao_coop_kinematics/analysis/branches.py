"""Every closure branch for given actuated joints: the passive joints by closure from many
deterministic starts, deduplicated.

For a scheme and the values of its 4 actuated joints, eq. 2 has in general several
solutions for the 6 others (the assembly modes of the closed chain). Each start is a point
of a Halton sequence over NAO's ranges of the dependent joints (not scrambled: the same
starts on every run), the first one being the given warm start; every converged solve is
kept once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.stats import qmc

from nao_coop_kinematics.analysis.margins import nearest, singularity_margins
from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.schemes import Scheme

MIN_STARTS = 32
SAME_BRANCH = 1e-6  # rad: two solutions closer than this (every joint, modulo 2 pi) are one
CLOSED = 1e-10  # residual below which a solve has closed the loop (m and rad)


@dataclass(frozen=True)
class Branch:
    """One solution of the closure."""

    q: np.ndarray  # 10 MDH angles [rad], dependent joints wrapped to (-pi, pi]
    residual: float  # norm of log6(11T10) [m, rad]
    margin: float  # the smallest margin of margins.singularity_margins
    nearest: str  # its singularity kind
    in_range: bool  # all 10 angles within NAO's ranges


def wrap(angles: np.ndarray) -> np.ndarray:
    """Angles to (-pi, pi]."""
    return np.pi - np.mod(np.pi - np.asarray(angles, dtype=float), 2.0 * np.pi)


def starts(lower: np.ndarray, upper: np.ndarray, scheme: Scheme, warm: np.ndarray, count: int) -> np.ndarray:
    """The deterministic starting points: ``warm`` first, then a Halton sequence over the
    dependent joints' ranges (the actuated entries are replaced by the solver)."""
    points = qmc.Halton(d=len(scheme.dependent), scramble=False).random(count)[1:]  # [0] is the corner
    dep = scheme.dependent
    out = np.tile(np.asarray(warm, dtype=float), (count, 1))
    out[1:, dep] = lower[dep] + points * (upper[dep] - lower[dep])
    return out


def solve_branches(
    chain: ClosedChain,
    scheme: Scheme,
    q_act: np.ndarray,
    warm: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    count: int = MIN_STARTS,
    tol: float = SAME_BRANCH,
) -> list[Branch]:
    """The closure branches found for the actuated values ``q_act``.

    Args:
        chain: the closed chain of the grasped object.
        scheme: the actuation scheme.
        q_act: the 4 actuated joints' MDH angles [rad], in the scheme's joint order.
        warm: a full configuration (10 MDH angles) tried first, e.g. the grasp.
        lower: NAO's ranges in MDH angles, lower ends [rad] (the starts are drawn within them).
        upper: the upper ends [rad].
        count: the number of starts (at least ``MIN_STARTS``).
        tol: two solutions are one branch when every joint differs by less [rad].

    Returns:
        The distinct branches, the largest margin first.
    """
    if count < MIN_STARTS:
        raise ValueError(f"at least {MIN_STARTS} starts, got {count}")
    q_act = np.asarray(q_act, dtype=float)
    found: list[Branch] = []
    for start in starts(np.asarray(lower, float), np.asarray(upper, float), scheme, warm, count):
        result = chain.solve_positions(scheme, q_act, start, tol=1e-12, max_iterations=100)
        if result.residual > CLOSED:
            continue
        q = result.q.copy()
        q[scheme.dependent] = wrap(q[scheme.dependent])
        if any(np.max(np.abs(wrap(q - b.q))) < tol for b in found):
            continue
        kind, margin = nearest(singularity_margins(chain, q, scheme))
        found.append(
            Branch(
                q=q,
                residual=chain.residual(q),
                margin=margin,
                nearest=kind,
                in_range=bool(np.all((q >= lower - 1e-12) & (q <= upper + 1e-12))),
            )
        )
    return sorted(found, key=lambda b: -b.margin if math.isfinite(b.margin) else math.inf)
