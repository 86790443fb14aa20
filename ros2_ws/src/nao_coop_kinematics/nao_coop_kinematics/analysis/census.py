"""The scheme census (Section 4): admissibility of all 210 schemes, with the reason.

A scheme is inadmissible when its global wrench system (eq. 30) degenerates at every
configuration: checked over many random closed configurations (random objects). The
largest smallest-singular-value seen, of the global wrench system and of J_s,dep, says
how far from degenerate the best sample was. For an inadmissible scheme, the free twist
reciprocal to all wrenches is found and its axis named geometrically.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.analysis.screws import describe_free_motion, reciprocal, screw_system, smallest_singular_value
from nao_coop_kinematics.closure.closure import ClosedChain, dependent_sigma
from nao_coop_kinematics.closure.sampling import random_grasp
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.schemes import Scheme

# A scheme is admissible when some sample has both figures above this threshold.
ADMISSIBLE_SIGMA = 1e-6


@dataclass(frozen=True)
class SchemeVerdict:
    scheme: Scheme
    admissible: bool
    reason: str | None  # names the free motion when inadmissible
    max_min_sigma_wrench: float  # largest smallest singular value of W over the samples
    max_min_sigma_dep: float  # same for J_s,dep (scaled by the characteristic length)
    samples: int


def census(
    chains_and_configurations: list[tuple[ClosedChain, np.ndarray]], schemes: list[Scheme]
) -> list[SchemeVerdict]:
    """Verdicts for ``schemes`` from the given closed configurations (one object each)."""
    best_wrench = {s: 0.0 for s in schemes}
    best_dep = {s: 0.0 for s in schemes}
    reasons: dict[Scheme, str] = {}
    for chain, q in chains_and_configurations:
        axes, points, named, origin = chain.joint_axes(q)
        system = screw_system(axes, points, origin, named)
        constraint = system.all_constraint_wrenches()
        actuation = {j: system.actuation_wrench(j) for j in range(10)}
        jacobian = chain.constraint_jacobian(q)
        for scheme in schemes:
            wrenches = np.hstack([constraint, np.column_stack([actuation[j] for j in scheme.actuated])])
            sigma = smallest_singular_value(wrenches)
            best_wrench[scheme] = max(best_wrench[scheme], sigma)
            best_dep[scheme] = max(best_dep[scheme], dependent_sigma(jacobian, scheme.dependent))
            if scheme not in reasons and sigma < ADMISSIBLE_SIGMA:
                free = reciprocal(wrenches, tol=1e-6)
                reasons[scheme] = describe_free_motion(free, system.points)
    verdicts = []
    for scheme in schemes:
        admissible = best_wrench[scheme] > ADMISSIBLE_SIGMA and best_dep[scheme] > ADMISSIBLE_SIGMA
        verdicts.append(
            SchemeVerdict(
                scheme=scheme,
                admissible=admissible,
                reason=None if admissible else reasons.get(scheme, "degenerate"),
                max_min_sigma_wrench=best_wrench[scheme],
                max_min_sigma_dep=best_dep[scheme],
                samples=len(chains_and_configurations),
            )
        )
    return verdicts


def sample_closed_configurations(
    model: pin.Model, lower: np.ndarray, upper: np.ndarray, count: int, seed: int
) -> list[tuple[ClosedChain, np.ndarray]]:
    """``count`` random objects: grasp configurations uniform within the ranges, each
    closed by construction, with the chain of its own object."""
    rng = np.random.default_rng(seed)
    samples = []
    for _ in range(count):
        q = random_grasp(lower, upper, rng)
        samples.append((ClosedChain(with_grasp(model, q, None)), q))
    return samples


def admissibility(
    model: pin.Model, lower: np.ndarray, upper: np.ndarray, samples: int = 30, seed: int = 0
) -> dict[Scheme, SchemeVerdict]:
    """The verdict of every four-joint scheme over ``samples`` random closed configurations
    (the scheme manager's and the kinematics node's: same samples, same verdicts)."""
    from nao_coop_kinematics.schemes import all_schemes

    return {
        v.scheme: v for v in census(sample_closed_configurations(model, lower, upper, samples, seed), all_schemes())
    }
