"""NAO's joint ranges as stops on the closed chain: a joint that an integration step took
past its range is put back on it and held there, and the rest of the chain is projected
back onto the closure with the stopped joints fixed (an inelastic stop). Pure."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from nao_coop_kinematics.closure.closure import ClosedChain


@dataclass(frozen=True)
class StopResult:
    q: np.ndarray
    qd: np.ndarray
    stopped: np.ndarray  # (10,) bool: the joints held at a stop this step
    residual: float  # closure residual after the projection


def apply_stops(
    chain: ClosedChain,
    q: np.ndarray,
    qd: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    tol: float = 1e-12,
    max_iterations: int = 20,
) -> StopResult:
    """Put the joints past their range on it, stop their outward motion, re-close the chain.

    Args:
        chain: the closed chain.
        q, qd: the state after an integration step (MDH).
        lower, upper: the joint ranges (MDH).
        tol: the closure residual to reach.
        max_iterations: of the least-norm Gauss-Newton projection.

    Returns:
        The state on the stops and the closure; unchanged when no joint is past its range.
    """
    q = np.array(q, float)
    qd = np.array(qd, float)
    below, above = q < lower, q > upper
    stopped = below | above
    if not stopped.any():
        return StopResult(q, qd, stopped, chain.residual(q))
    q = np.clip(q, lower, upper)
    # a stop takes only the motion into it: a joint already moving back out keeps its rate
    qd[(below & (qd < 0)) | (above & (qd > 0))] = 0.0
    q = chain.project(q, free=~stopped, tol=tol, max_iterations=max_iterations)
    residual = chain.residual(q)
    jacobian = chain.constraint_jacobian_at_current()
    held = stopped & (qd == 0.0)
    moving = ~held
    # rates onto the closure with the held joints at rest: least-norm correction of the others
    correction = np.linalg.lstsq(jacobian[:, moving], jacobian @ qd, rcond=None)[0]
    qd[moving] -= correction
    return StopResult(q, qd, stopped, residual)
