"""The census per number of motors K = 4..10: admissibility of every K-joint actuated set.

A set is admissible when rank(N_A) = 4 at generic configurations (:mod:`actuation`): checked
over random closed configurations (random objects), it is admissible when the largest
smallest singular value of N_A seen exceeds ``ADMISSIBLE_SIGMA``. Otherwise the admissible
motions that leave every actuated joint still are free: the reason names the object's
motion along them (a screw axis through the named points, as in the 4-joint census), and
the joints that move.

Since rank(N_A) = 4 needs 4 independent rows, a K-set is admissible exactly when it
contains an admissible 4-joint scheme; ``minimal_admissible`` counts them (a cross-check the
tests make).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from nao_coop_kinematics.actuation import (
    ActuatedSet,
    actuated_sigma,
    all_actuated_sets,
    free_motion,
    mirror_classes,
    motion_basis,
)
from nao_coop_kinematics.analysis.screws import describe_free_motion
from nao_coop_kinematics.closure.closure import ClosedChain

ADMISSIBLE_SIGMA = 1e-6


@dataclass(frozen=True)
class ActuatedVerdict:
    actuated: ActuatedSet
    admissible: bool
    reason: str | None  # the free motion, when inadmissible
    max_min_sigma: float  # largest smallest singular value of N_A over the samples
    samples: int


def _object_twist_paper(chain: ClosedChain, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """The object's twist [omega; v_O] (the screw convention of :mod:`screws`), frame 0 axes."""
    twist = chain.object_jacobian(q) @ qd  # Pinocchio order [v; omega]
    return np.concatenate([twist[3:], twist[:3]])


def describe_free(chain: ClosedChain, q: np.ndarray, free: np.ndarray, tol: float = 1e-6) -> str:
    """Name the free motions (columns: admissible joint rates, actuated joints still).

    Args:
        chain: the closed chain of the configuration's object.
        q: the closed configuration.
        free: 10 x m joint rates (see :func:`actuation.free_motion`).
        tol: joint rates below this (relative to the largest) count as still.

    Returns:
        e.g. "free rotation about A1A2 (joints 1, 6 move)".
    """
    if free.shape[1] == 0:
        return ""
    _, _, named, origin = chain.joint_axes(q)
    points = {name: p - origin for name, p in named.items()}
    twists = np.column_stack([_object_twist_paper(chain, q, free[:, c]) for c in range(free.shape[1])])
    moving = sorted(
        {
            j + 1
            for c in range(free.shape[1])
            for j in np.flatnonzero(np.abs(free[:, c]) > tol * np.abs(free[:, c]).max())
        }
    )
    return f"{describe_free_motion(twists, points)} (joints {', '.join(map(str, moving))} move)"


def actuated_census(chains_and_configurations: list[tuple[ClosedChain, np.ndarray]], k: int) -> list[ActuatedVerdict]:
    """Verdicts for the C(10, k) sets of k actuated joints, in lexicographic order.

    Args:
        chains_and_configurations: random closed configurations, each with its object's
            chain (:func:`census.sample_closed_configurations`).
        k: the number of actuated joints, 4 to 10.

    Returns:
        One verdict per set.
    """
    sets = all_actuated_sets(k)
    best = {s: 0.0 for s in sets}
    reasons: dict[ActuatedSet, str] = {}
    bases = [(chain, q, motion_basis(chain.constraint_jacobian(q))) for chain, q in chains_and_configurations]
    for _chain, _q, basis in bases:
        for s in sets:
            best[s] = max(best[s], actuated_sigma(basis, s.actuated))
    for s in sets:
        if best[s] > ADMISSIBLE_SIGMA:
            continue
        chain, q, basis = bases[0]
        reasons[s] = describe_free(chain, q, free_motion(basis, s.actuated))
    return [
        ActuatedVerdict(
            actuated=s,
            admissible=best[s] > ADMISSIBLE_SIGMA,
            reason=reasons.get(s),
            max_min_sigma=best[s],
            samples=len(chains_and_configurations),
        )
        for s in sets
    ]


def actuated_records(verdicts: list[ActuatedVerdict], minimal_admissible: set) -> list[dict]:
    """Rows for the ``schemes --actuated K`` command, in the verdicts' order.

    Args:
        verdicts: from :func:`actuated_census`.
        minimal_admissible: the admissible 4-joint schemes (``schemes.Scheme``).

    Returns:
        Per set: mask, 1-based joints, mirror class and mirror mask, admissible, reason,
        the margin, and how many admissible 4-joint schemes it contains.
    """
    classes = mirror_classes([v.actuated for v in verdicts])
    records = []
    for verdict in verdicts:
        s = verdict.actuated
        records.append(
            {
                "mask": s.mask,
                "actuated": s.joint_numbers,
                "k": s.k,
                "mirror_class": classes[s],
                "mirror_mask": s.mirror().mask,
                "self_symmetric": s.self_symmetric,
                "admissible": verdict.admissible,
                "reason": verdict.reason,
                "cooperative": s.cooperative,
                "min_sigma": verdict.max_min_sigma,
                "minimal_admissible": sum(m in minimal_admissible for m in s.minimal_schemes()),
            }
        )
    return records


def actuated_totals(records: list[dict]) -> dict:
    """Counts over the records: sets, mirror classes, admissible (sets and classes), reasons."""
    admissible = [r for r in records if r["admissible"]]
    return {
        "sets": len(records),
        "mirror_classes": len({r["mirror_class"] for r in records}),
        "admissible": len(admissible),
        "admissible_classes": len({r["mirror_class"] for r in admissible}),
        "inadmissible": len(records) - len(admissible),
        "reasons": {
            reason: sum(r["reason"] == reason for r in records)
            for reason in sorted({r["reason"] for r in records if r["reason"]})
        },
    }
