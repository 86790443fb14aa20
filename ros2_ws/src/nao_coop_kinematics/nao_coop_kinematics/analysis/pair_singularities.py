"""The singularities of any described pair, found numerically over its workspace.

At a closed configuration with N the basis of the admissible joint rates (J_c N = 0):

- a **parallel** (closure) singularity of scheme A: N_A is singular, so the actuated joints no
  longer fix the passive ones (J_c,D singular when J_c has rank 6). Its margin, the smallest
  singular value of N_A, is the scheme's own;
- a **serial** singularity: J_obj N, the object's twists over the admissible motions, loses rank:
  a motion of the closed chain leaves the object still and the object loses a degree of freedom.
  Its margin, the smallest singular value of J_obj N (translations by the characteristic
  length), belongs to the closed chain, not to a scheme: J_act = J_obj N N_A^-1 degenerates
  only where J_obj N does or N_A does.

Over ``samples`` random configurations within the limits (each closed by its own object, as
the census), each admissible scheme's share of samples within ``threshold`` of a parallel
singularity and its worst configuration; the same for the serial one. Exact singularities
have measure zero: the shares count the near ones. Table 3 stays NAO's (analysis/table3.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from nao_coop_kinematics.analysis.pair_census import PairCensus, closed_samples
from nao_coop_kinematics.closure.pair_constraint import frame_jacobian, motion_basis, scaled
from nao_coop_kinematics.model.arm_pair import ArmPair

NEAR = 1e-2  # a margin below this counts as near a singularity (N_A's columns are orthonormal: <= 1)


@dataclass(frozen=True)
class Nearness:
    """How a kind of singularity shows over the samples: the share within the threshold, the
    smallest margin seen and its configuration (description order, rad)."""

    share: float
    worst_sigma: float
    worst_q: np.ndarray


@dataclass(frozen=True)
class PairSingularities:
    samples: int
    threshold: float
    serial: Nearness
    parallel: dict[tuple[int, ...], Nearness]  # per admissible scheme


def pair_singularities(
    pair: ArmPair, census: PairCensus, samples: int = 100, seed: int = 1, threshold: float = NEAR
) -> PairSingularities:
    """The serial and each admissible scheme's parallel singularities (module docstring).

    Args:
        pair: the arms; census: its census (the admissible schemes, the generic rank).
        samples, seed: the random configurations (another seed than the census's by default).
        threshold: the margin below which a sample counts as near a singularity.
    """
    schemes = np.array([v.actuated for v in census.admissible], dtype=int).reshape(-1, census.mobility.m)
    data = pair.model.createData()
    taken, near_parallel = 0, np.zeros(len(schemes))
    worst_parallel = np.full(len(schemes), np.inf)
    worst_parallel_q = np.zeros((len(schemes), pair.n))
    serial_near, serial_worst, serial_q = 0, np.inf, np.zeros(pair.n)
    m = census.mobility.m
    for q in closed_samples(pair, samples, seed):
        if (basis := motion_basis(pair, data, q, m)) is None:
            continue  # a special configuration of the chain itself: its basis has another size
        taken += 1
        margin = np.linalg.svd(basis[schemes], compute_uv=False)[:, -1]
        near_parallel += margin < threshold
        lower = margin < worst_parallel
        worst_parallel[lower], worst_parallel_q[lower] = margin[lower], q
        object_twists = scaled(frame_jacobian(pair, data, pair.object_frame) @ basis, pair.length_scale)
        serial = float(np.linalg.svd(object_twists, compute_uv=False)[-1])
        serial_near += serial < threshold
        if serial < serial_worst:
            serial_worst, serial_q = serial, q
    share = 1.0 / max(taken, 1)
    parallel = {
        tuple(int(j) for j in row): Nearness(
            float(near_parallel[i] * share), float(worst_parallel[i]), worst_parallel_q[i]
        )
        for i, row in enumerate(schemes)
    }
    return PairSingularities(taken, threshold, Nearness(serial_near * share, serial_worst, serial_q), parallel)
