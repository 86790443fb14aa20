"""How far a closed configuration is from each kind of singularity of Section 6.

Every margin is a smallest singular value of a unit-free matrix (linear parts divided by
``units.LENGTH_SCALE``, screws normalised): 0 at the singularity, of order 1 far from it.
"""

from __future__ import annotations

import numpy as np

from nao_coop_kinematics.analysis.screws import scale, screw_system, smallest_singular_value
from nao_coop_kinematics.closure.closure import ClosedChain, dependent_sigma
from nao_coop_kinematics.schemes import Scheme

ARMS = ("right", "left")


def _sigma(screws: np.ndarray) -> float:
    """smallest_singular_value, 0 for a system with a null screw (a degenerate actuation
    wrench is returned as zeros, which cannot be normalised)."""
    if np.any(np.linalg.norm(scale(screws), axis=0) < 1e-12):
        return 0.0
    return smallest_singular_value(screws)


def singularity_margins(chain: ClosedChain, q: np.ndarray, scheme: Scheme) -> dict[str, float]:
    """The margin to each singularity at ``q``.

    Args:
        chain: the closed chain (its object).
        q: a closed configuration, 10 MDH angles [rad].
        scheme: the actuation scheme.

    Returns:
        ``{"actuation": ..., "serial right arm": ..., "serial left arm": ..., "constraint": ...}``:
        actuation: J_s,dep (the actuated joints fix the others) and the scheme's wrench
        system, whichever is nearer to degenerate; serial: each arm's twist system (rank 5);
        constraint: the two arms' constraint wrenches (independent).
    """
    q = np.asarray(q, dtype=float)
    axes, points, named, origin = chain.joint_axes(q)
    system = screw_system(axes, points, origin, named)
    margins = {
        "actuation": min(
            dependent_sigma(chain.constraint_jacobian(q), scheme.dependent),
            _sigma(system.global_wrenches(scheme.actuated)),
        )
    }
    for k, arm in enumerate(ARMS):
        margins[f"serial {arm} arm"] = _sigma(system.arm_twists(k))
    # one wrench per arm, two at an arm singularity: dependent columns are the degeneracy
    margins["constraint"] = _sigma(system.all_constraint_wrenches())
    return margins


def nearest(margins: dict[str, float]) -> tuple[str, float]:
    """The singularity with the smallest margin, and that margin."""
    kind = min(margins, key=margins.get)
    return kind, margins[kind]
