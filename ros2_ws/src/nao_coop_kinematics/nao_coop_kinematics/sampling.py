"""Random closed configurations, seeded and reproducible.

The paper's "arbitrarily shaped rigid object" is the rigid transform between the two
hands at a random grasp configuration within NAO's joint ranges: that configuration is
closed by construction (it defines frame 11). Further configurations of the same object
come from closure: move the actuated joints of a scheme, solve for the others.
"""
from __future__ import annotations

import numpy as np

from .closure import ClosedChain, ClosureResult
from .schemes import Scheme


def random_grasp(lower: np.ndarray, upper: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A grasp configuration, uniform within the joint ranges (MDH angles)."""
    return rng.uniform(lower, upper)


def within(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> bool:
    return bool(np.all(q >= lower) and np.all(q <= upper))


def nearby_closed_configuration(chain: ClosedChain, scheme: Scheme, q_closed: np.ndarray,
                                rng: np.random.Generator, spread: float,
                                lower: np.ndarray | None = None, upper: np.ndarray | None = None,
                                attempts: int = 20) -> ClosureResult | None:
    """Another closed configuration of the same object: the actuated joints of ``scheme``
    moved by up to ``spread`` rad (uniform), the dependent ones solved from ``q_closed``.

    With ``lower``/``upper``, the result must stay within them. None after ``attempts``
    failures (every failure is a solve that did not converge or left the ranges).
    """
    actuated = list(scheme.actuated)
    for _ in range(attempts):
        q_act = q_closed[actuated] + rng.uniform(-spread, spread, size=len(actuated))
        if lower is not None and upper is not None:
            q_act = np.clip(q_act, lower[actuated], upper[actuated])
        result = chain.solve_positions(scheme, q_act, q_closed)
        if result.ok and (lower is None or within(result.q, lower, upper)):
            return result
    return None
