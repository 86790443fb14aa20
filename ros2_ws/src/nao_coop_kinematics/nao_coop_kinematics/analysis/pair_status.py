"""A described pair's status under one actuated set at one configuration: what ``nao-coop
analyze`` prints for NAO (analysis/singularities.py), for any pair of arms.

At a configuration q closed for the object (the description's, or another grasp), with N the
orthonormal basis of the joint rates that keep the loop closed (J_c N = 0):

- the closed chain's **degrees of freedom** there, N - rank J_c (translations scaled by the
  characteristic length); where they differ from the generic mobility m, q is a special
  configuration of the chain itself;
- the **object motion**, "kTmR" from the object's twists over the admissible motions, J_obj N
  (analysis/screws.motion_type);
- the **parallel margin** of the set A: the smallest singular value of N_A (its m-th, for a
  redundant set of k > m joints). 0: the motors leave a motion free (named in words, as the
  census names it, pair_census.describe_free);
- the **serial margin**: the smallest singular value of J_obj N, scaled (its min(6, m)-th): 0
  when the object's twists over the admissible motions lose a direction, whatever the motors
  (pair_singularities). With m > 6 (Baxter: 8) some motion always leaves the object still; the
  margin measures the object's own freedoms.

The kind is the first that holds: special, parallel, serial, else regular.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.analysis.pair_census import ADMISSIBLE_SIGMA, describe_free
from nao_coop_kinematics.analysis.screws import motion_type
from nao_coop_kinematics.closure.pair_constraint import (
    constraint_jacobian,
    frame_jacobian,
    motion_basis,
    numeric_rank,
    scaled,
)
from nao_coop_kinematics.model.arm_pair import ArmPair

SINGULAR = ADMISSIBLE_SIGMA  # a margin at or below this is a singularity (the census's threshold)


@dataclass(frozen=True)
class PairStatus:
    """See the module docstring; margins are NaN where the chain's basis has another size."""

    kind: str
    dof: int  # N - rank J_c at q
    mobility: int  # the generic m
    rank_j_c: int
    motion_type: str
    parallel_margin: float
    serial_margin: float
    free: str  # what the motors leave free, at a parallel singularity ("" otherwise)

    @property
    def margin(self) -> float:
        """The nearer singularity's margin (NaN at a special configuration)."""
        return min(self.parallel_margin, self.serial_margin)


def _object_twists(pair: ArmPair, data: pin.Data, basis: np.ndarray) -> np.ndarray:
    """J_obj N in screw order [omega; v], scaled: the object's motions (columns)."""
    twists = scaled(frame_jacobian(pair, data, pair.object_frame) @ basis, pair.length_scale)
    return np.vstack([twists[3:], twists[:3]])


def pair_status(pair: ArmPair, q: np.ndarray, actuated: tuple[int, ...], m: int) -> PairStatus:
    """The status of the set ``actuated`` at ``q`` (module docstring).

    Args:
        pair: the arms.
        q: the configuration [rad], description order; the object is taken where q holds it.
        actuated: the actuated joints, sorted indices in the description's order, at least m.
        m: the pair's generic mobility (pair_census.mobility).

    Returns:
        The status; its margins are 0 at a singularity, about 1 far from one.

    Raises:
        ValueError: fewer than m actuated joints (they cannot fix the chain's m freedoms).
    """
    if len(actuated) < m:
        raise ValueError(f"{len(actuated)} actuated joints for a mobility of {m}: at least {m} are needed")
    data = pair.model.createData()
    q = np.asarray(q, dtype=float)
    sigmas = np.linalg.svd(scaled(constraint_jacobian(pair, data, q), pair.length_scale), compute_uv=False)
    rank = numeric_rank(sigmas)
    basis = motion_basis(pair, data, q, m)
    if basis is None:
        return PairStatus("special", pair.n - rank, m, rank, "", float("nan"), float("nan"), "")
    twists = _object_twists(pair, data, basis)  # frame_jacobian reads the kinematics motion_basis computed
    object_sigmas = np.linalg.svd(twists, compute_uv=False)
    serial = float(object_sigmas[-1])
    object_rank = int(np.sum(object_sigmas > SINGULAR * max(object_sigmas[0], 1.0)))
    u = np.linalg.svd(twists)[0][:, :object_rank]
    parallel = float(np.linalg.svd(basis[list(actuated)], compute_uv=False)[m - 1])
    free = ""
    if parallel <= SINGULAR:
        kind = "parallel singularity"
        free = describe_free(pair, data, q, basis, actuated) if len(actuated) == m else "a motion left free"
    elif serial <= SINGULAR:
        kind = "serial singularity"
    else:
        kind = "regular"
    return PairStatus(kind, pair.n - rank, m, rank, motion_type(u), parallel, serial, free)
