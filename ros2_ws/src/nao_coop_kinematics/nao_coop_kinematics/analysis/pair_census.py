"""Mobility and the scheme census of any described pair (model/arm_pair.py).

- **Mobility** m = N - rank J_c, found, not assumed: J_c (its linear rows divided by the
  characteristic length) at several random closed configurations, each rank read at the
  largest gap of its singular values (a gap of at least ``RANK_GAP``, or values below
  ``RANK_TOL`` of the largest), and the largest rank kept. A special pose (two arms facing
  each other symmetrically) may be rank-deficient; random ones are not.
- **Admissibility**: m actuated joints A drive the object and fix the rest exactly when N_A,
  the rows A of a basis N of the admissible joint rates (J_c N = 0), is regular (the test of
  the redundant census, actuation.actuated_sigma). A scheme is admissible when its smallest
  singular value of N_A exceeds ``ADMISSIBLE_SIGMA`` at some sample. For NAO this is the
  census of Section 4 (tests/kinematics/test_pair_census.py compares the two).
- **The reason** of an inadmissible scheme: the motion left free with A still, at the last
  sample: the object's twist named by its axis (the joints whose axis it is, or a point and
  a direction), or, when the object stays still, the passive joints that move.

All C(N, m) schemes' N_A at a sample are one batched SVD: the 3003 of two 7-joint arms cost
about as much as NAO's 210 did one by one.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.actuation import free_motion
from nao_coop_kinematics.analysis.screws import twist_axis
from nao_coop_kinematics.closure.pair_constraint import (
    constraint_jacobian,
    frame_jacobian,
    motion_basis,
    numeric_rank,
    random_configuration,
    scaled,
)
from nao_coop_kinematics.model.arm_pair import ArmPair

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

ADMISSIBLE_SIGMA = 1e-6  # as the NAO census (analysis/census.py)
STILL = 1e-7  # a twist (scaled) or a joint rate below this is still


class MobilityError(ValueError):
    """The pair has no mobility to actuate (m = 0), or no sample could be taken."""


@dataclass(frozen=True)
class Mobility:
    """m = N - rank, from ``samples`` random configurations; ``sigmas`` the singular values of
    the sample of largest rank (scaled J_c)."""

    n: int
    rank: int
    m: int
    samples: int
    sigmas: np.ndarray


@dataclass(frozen=True)
class PairVerdict:
    """One scheme: the actuated joints (description order), the verdict, why, and the smallest
    singular value of N_A: at the sample that showed it admissible, the largest of all the
    samples for an inadmissible one."""

    actuated: tuple[int, ...]
    admissible: bool
    reason: str
    max_sigma: float


@dataclass(frozen=True)
class PairCensus:
    mobility: Mobility
    verdicts: tuple[PairVerdict, ...]

    @property
    def admissible(self) -> list[PairVerdict]:
        return [v for v in self.verdicts if v.admissible]


def closed_samples(pair: ArmPair, count: int, seed: int) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    return [random_configuration(pair, rng) for _ in range(count)]


def mobility(pair: ArmPair, samples: int = 20, seed: int = 0) -> Mobility:
    """The generic mobility (module docstring).

    Raises:
        MobilityError: m = 0 (the loop leaves nothing to actuate).
    """
    data = pair.model.createData()
    best, best_sigmas = -1, np.zeros(0)
    for q in closed_samples(pair, samples, seed):
        sigmas = np.linalg.svd(scaled(constraint_jacobian(pair, data, q), pair.length_scale), compute_uv=False)
        if (rank := numeric_rank(sigmas)) > best:
            best, best_sigmas = rank, sigmas
    m = pair.n - best
    if m <= 0:
        raise MobilityError(
            f"{pair.name}: mobility {m} ({pair.n} joints, J_c of rank {best}): the closed chain cannot move"
        )
    return Mobility(pair.n, best, m, samples, best_sigmas)


def all_schemes(n: int, m: int) -> np.ndarray:
    """Every set of m of n joints, lexicographic, as rows of indices (C(n, m) x m)."""
    return np.array(list(itertools.combinations(range(n), m)), dtype=int).reshape(-1, m)


def smallest_sigmas(basis: np.ndarray, schemes: np.ndarray) -> np.ndarray:
    """Each scheme's smallest singular value of N_A, one batched SVD."""
    return np.linalg.svd(basis[schemes], compute_uv=False)[:, -1]


def describe_free(pair: ArmPair, data: pin.Data, q: np.ndarray, basis: np.ndarray, actuated: tuple[int, ...]) -> str:
    """What moves with the actuated joints still, in words (module docstring)."""
    free = free_motion(basis, actuated)
    if free.shape[1] == 0:
        return "degenerate"
    pin.computeJointJacobians(pair.model, data, pair.to_pinocchio(q))
    pin.updateFramePlacements(pair.model, data)
    j_object = frame_jacobian(pair, data, pair.object_frame)
    twists = scaled(j_object @ free, pair.length_scale)
    moving = np.linalg.norm(twists, axis=0) > STILL
    if not moving.any():
        rates = np.abs(free).max(axis=1)
        joints = [pair.joint_names[j] for j in range(pair.n) if rates[j] > STILL]
        return f"self-motion of {', '.join(joints)} with the object still"
    if free.shape[1] > 1:
        return f"{free.shape[1]} free motions of the object"
    twist = j_object @ free[:, 0]
    return "free " + _axis_words(pair, data, twist, data.oMf[pair.object_frame].translation)


def words_direction(direction: np.ndarray) -> list[float]:
    """A line's direction as the words give it: its largest component positive, to 3 decimals, no -0.0."""
    d = direction if direction[np.argmax(np.abs(direction))] > 0 else -direction
    return (np.round(d, 3) + 0.0).tolist()


def _axis_words(pair: ArmPair, data: pin.Data, twist: np.ndarray, origin: np.ndarray) -> str:
    """A twist (Pinocchio order, linear at ``origin``) named by its axis."""
    v, w = twist[:3], twist[3:]
    axis = twist_axis(np.concatenate([w, v - np.cross(w, origin)]))  # [omega; v at the world origin]
    direction = words_direction(axis.direction)
    if np.isinf(axis.pitch):
        return f"translation along {direction}"
    tol = 1e-6 * pair.length_scale
    along_axis, through = [], []  # joints whose axis is the twist's; joints whose origin is on it
    for j, name in enumerate(pair.joint_names):
        joint = pair.model.getJointId(name)
        column = pin.getJointJacobian(pair.model, data, joint, LWA)[:, pair.v_index[j]]
        point, along = data.oMi[joint].translation, column[3:] / np.linalg.norm(column[3:])
        if np.linalg.norm(np.cross(point - axis.point, axis.direction)) < tol:
            through.append(name)
            if np.linalg.norm(np.cross(along, axis.direction)) < 1e-6:
                along_axis.append(name)
    kind = "rotation" if abs(axis.pitch) < tol else f"screw motion (pitch {axis.pitch:.3g} m)"
    if along_axis:
        return f"{kind} about the axis of {', '.join(along_axis)}"
    if len(through) >= 2:
        return f"{kind} about the line through the joints {', '.join(through)}"
    return f"{kind} about the axis through {np.round(axis.point, 4).tolist()} along {direction}"


def pair_census(pair: ArmPair, samples: int = 40, seed: int = 0, moving: Mobility | None = None) -> PairCensus:
    """Every scheme's verdict over ``samples`` random closed configurations (module docstring).

    Args:
        pair: the arms.
        samples, seed: the random configurations (the same seed gives the same verdicts).
        moving: the mobility, when found already (:func:`mobility` otherwise, same seed).

    Returns:
        The mobility and one verdict per scheme, lexicographic in the description's order.
    """
    moving = moving if moving is not None else mobility(pair, seed=seed)
    schemes = all_schemes(pair.n, moving.m)
    best = np.zeros(len(schemes))
    open_ = np.ones(len(schemes), dtype=bool)  # not yet found admissible
    data = pair.model.createData()
    last: tuple[np.ndarray, np.ndarray] | None = None
    for q in closed_samples(pair, samples, seed):
        if (basis := motion_basis(pair, data, q, moving.m)) is None:
            continue  # a special sample: its basis has the wrong size
        last = (q, basis)
        if not open_.any():
            continue
        # |det N_A| <= its smallest singular value (N's columns are orthonormal): a cheap test
        # settles most schemes at the first sample; the SVD runs only on the ones it settles or leaves open
        candidates = np.nonzero(open_)[0]
        determinant = np.abs(np.linalg.det(basis[schemes[candidates]]))
        settled = candidates[determinant > ADMISSIBLE_SIGMA]
        doubtful = candidates[determinant <= ADMISSIBLE_SIGMA]
        for group in (settled, doubtful):
            if group.size:
                best[group] = np.maximum(best[group], smallest_sigmas(basis, schemes[group]))
        open_[settled] = False
    if last is None:
        raise MobilityError(f"{pair.name}: no sample of generic rank {moving.rank} in {samples}")
    verdicts = []
    for row, sigma in zip(schemes, best):
        actuated = tuple(int(j) for j in row)
        admissible = bool(sigma > ADMISSIBLE_SIGMA)
        reason = "" if admissible else describe_free(pair, data, last[0], last[1], actuated)
        verdicts.append(PairVerdict(actuated, admissible, reason, float(sigma)))
    return PairCensus(moving, tuple(verdicts))
