"""Random closed configurations, seeded and reproducible.

The paper's "arbitrarily shaped rigid object" is the rigid transform between the two
hands at a random grasp configuration within NAO's joint ranges: that configuration is
closed by construction (it defines frame 11). Further configurations of the same object
come from closure: move the actuated joints of a scheme, solve for the others.
"""

from __future__ import annotations

import numpy as np

from nao_coop_kinematics.closure.closure import ClosedChain, ClosureResult
from nao_coop_kinematics.schemes import Scheme


def random_grasp(lower: np.ndarray, upper: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A grasp configuration, uniform within the joint ranges (MDH angles)."""
    return rng.uniform(lower, upper)


def within(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> bool:
    return bool(np.all(q >= lower) and np.all(q <= upper))


def continue_closure(
    chain: ClosedChain, scheme: Scheme, q_closed: np.ndarray, q_act_target: np.ndarray, steps: int = 20
) -> ClosureResult:
    """Move the actuated joints of ``scheme`` in a straight line from their values in
    ``q_closed`` to ``q_act_target`` in ``steps`` solves, each warm-started by the last:
    the end stays on the closure branch of ``q_closed`` (a single Newton solve over a large
    move may land on another). Returns the last solve, or the first that failed."""
    actuated = scheme.actuated
    start = q_closed[actuated]
    q = q_closed
    result = None
    for fraction in np.linspace(0.0, 1.0, steps + 1)[1:]:
        result = chain.solve_positions(scheme, start + fraction * (q_act_target - start), q)
        if not result.ok:
            return result
        q = result.q
    assert result is not None
    return result


def nearby_closed_configuration(
    chain: ClosedChain,
    scheme: Scheme,
    q_closed: np.ndarray,
    rng: np.random.Generator,
    spread: float,
    lower: np.ndarray | None = None,
    upper: np.ndarray | None = None,
    attempts: int = 20,
    steps: int = 20,
) -> ClosureResult | None:
    """Another closed configuration of the same object, on the same closure branch: the
    actuated joints of ``scheme`` moved by up to ``spread`` rad (uniform), the dependent ones
    followed by continuation from ``q_closed``.

    With ``lower``/``upper``, the result must stay within them. None after ``attempts``
    failures (every failure is a solve that did not converge or left the ranges).
    """
    actuated = scheme.actuated
    for _ in range(attempts):
        q_act = q_closed[actuated] + rng.uniform(-spread, spread, size=len(actuated))
        if lower is not None and upper is not None:
            q_act = np.clip(q_act, lower[actuated], upper[actuated])
        result = continue_closure(chain, scheme, q_closed, q_act, steps)
        if result.ok and (lower is None or within(result.q, lower, upper)):
            return result
    return None
