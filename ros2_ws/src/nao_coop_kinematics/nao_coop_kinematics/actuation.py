"""Actuation with k >= 4 motors: the actuated set, the admissible motions and their rank.

A 4-motor scheme is :class:`schemes.Scheme` (unchanged). An :class:`ActuatedSet` is any set
of 4 to 10 actuated joints, with the same mask notation ("11100-10100"), the same mirror
(joint i <-> i + 5) and the 4-joint schemes it contains.

The closed chain moves with 4 degrees of freedom: its admissible joint rates are the null
space of the 6x10 constraint Jacobian J_s, spanned by the columns of N (10x4, J_s N = 0).
With the rows of the actuated joints N_A (k x 4), a motion is fixed by the actuated rates
(and every motion can be driven) exactly when rank(N_A) = 4. With N orthonormal, the
singular values of N_A are the cosines of the principal angles between the admissible
motions and the actuated joints' coordinate space: unit-free, in [0, 1], independent of
the basis chosen. For k = 4, N_A is regular exactly when J_s,dep is.
"""

from __future__ import annotations

import functools
import itertools
import re
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.linalg import lapack

from nao_coop_kinematics.schemes import N_ACTUATED, N_JOINTS, JointSet, Scheme, SchemeError, SchemeTable

MIN_ACTUATED = N_ACTUATED
DOF = 4  # degrees of freedom of the closed chain (Section 3)

_MASK = re.compile(r"^[01]{5}-[01]{5}$")


@dataclass(frozen=True, order=True)
class ActuatedSet(JointSet):
    """k actuated joints, 4 <= k <= 10: its identity is the sorted tuple ``joints`` (0-based),
    as :class:`schemes.Scheme`'s."""

    joints: tuple[int, ...]

    def __post_init__(self) -> None:
        if (
            not MIN_ACTUATED <= len(self.joints) <= N_JOINTS
            or len(set(self.joints)) != len(self.joints)
            or any(not 0 <= j < N_JOINTS for j in self.joints)
            or tuple(sorted(self.joints)) != self.joints
        ):
            raise SchemeError(f"an actuated set has 4 to 10 distinct joints of 0-9 in order, got {self.joints}")

    @property
    def k(self) -> int:
        return len(self.joints)

    @functools.cached_property
    def passive(self) -> list[int]:
        """The 10 - k passive joints."""
        return [j for j in range(N_JOINTS) if j not in self.joints]

    def minimal_schemes(self) -> list[Scheme]:
        """The 4-joint schemes made of these joints (C(k, 4) of them)."""
        return [Scheme(c) for c in itertools.combinations(self.joints, N_ACTUATED)]

    def as_scheme(self) -> Scheme:
        """The 4-joint :class:`Scheme` (SchemeError when k != 4)."""
        return Scheme(self.joints)

    @classmethod
    def of(cls, scheme: Scheme | ActuatedSet) -> ActuatedSet:
        return scheme if isinstance(scheme, ActuatedSet) else cls(tuple(scheme.actuated))


def all_actuated_sets(k: int) -> list[ActuatedSet]:
    """The C(10, k) sets of k actuated joints, in lexicographic order of their indices."""
    if not MIN_ACTUATED <= k <= N_JOINTS:
        raise SchemeError(f"the number of actuated joints must be 4 to 10, got {k}")
    return [ActuatedSet(c) for c in itertools.combinations(range(N_JOINTS), k)]


def parse_actuated(text: str, joint_names: list[str] | tuple[str, ...] | None = None) -> ActuatedSet:
    """A mask with 4 to 10 ones ("11100-10100") or comma-separated joint names."""
    text = text.strip()
    if not text:
        raise SchemeError("empty actuated set")
    if _MASK.match(text):
        bits = text.replace("-", "")
        actuated = tuple(j for j, bit in enumerate(bits) if bit == "1")
        if not MIN_ACTUATED <= len(actuated) <= N_JOINTS:
            raise SchemeError(f"mask {text!r} actuates {len(actuated)} joints, not 4 to 10")
        return ActuatedSet(actuated)
    if joint_names is None or ("," not in text and text not in joint_names):
        raise SchemeError(f"{text!r} is not 5+5 bits separated by a dash (like 11100-10100) nor joint names")
    names = [name.strip() for name in text.split(",")]
    unknown = [name for name in names if name not in joint_names]
    if unknown:
        raise SchemeError(f"unknown joint names {unknown} (known: {', '.join(joint_names)})")
    if len(set(names)) != len(names):
        raise SchemeError(f"duplicated joint names in {text!r}")
    if not MIN_ACTUATED <= len(names) <= N_JOINTS:
        raise SchemeError(f"{len(names)} joint names given, an actuated set has 4 to 10")
    return ActuatedSet(tuple(sorted(list(joint_names).index(name) for name in names)))


def mirror_classes(sets: list[ActuatedSet]) -> dict[ActuatedSet, int]:
    """1-based class number of each set: a set and its mirror share one, numbered in the
    order of the first member met in ``sets``."""
    number: dict[ActuatedSet, int] = {}
    for member in sets:
        if member not in number:
            number[member] = number[member.mirror()] = len(set(number.values())) + 1
    return number


def motion_basis(constraint: np.ndarray) -> np.ndarray:
    """N: an orthonormal basis (10x4) of the admissible joint rates, J_s N = 0.

    Args:
        constraint: J_s, 6x10, of full row rank (the chain's generic case).

    Returns:
        The last 4 right singular vectors of J_s (the null space does not depend on how
        its rows are scaled, so no length scale is needed). LAPACK's dgesdd directly: it
        runs every control cycle, and numpy's wrapper costs more than the 6x10 SVD.
    """
    _, _, vt, info = lapack.dgesdd(constraint, compute_uv=1, full_matrices=1)
    if info != 0:
        raise np.linalg.LinAlgError(f"dgesdd did not converge (info {info})")
    return vt[constraint.shape[0] :].T.copy()


def actuated_sigma(basis: np.ndarray, actuated: list[int] | tuple[int, ...]) -> float:
    """Smallest singular value of N_A (the 4th), 0 when fewer than 4 rows are actuated.

    Args:
        basis: N, 10x4, orthonormal (see :func:`motion_basis`).
        actuated: the actuated joint indices.

    Returns:
        A unit-free margin in [0, 1]: 0 where an admissible motion leaves every actuated
        joint still (the motors neither fix nor drive it).
    """
    rows = basis[list(actuated)]
    if rows.shape[0] < DOF:
        return 0.0
    return float(np.linalg.svd(rows, compute_uv=False)[DOF - 1])


def free_motion(basis: np.ndarray, actuated: list[int] | tuple[int, ...], tol: float = 1e-6) -> np.ndarray:
    """The admissible joint rates that leave the actuated joints still (10 x m, m >= 0).

    Args:
        basis: N, 10x4, orthonormal.
        actuated: the actuated joint indices.
        tol: singular values of N_A below this count as zero.

    Returns:
        N times the null space of N_A, orthonormal columns (m = 4 - rank(N_A)).
    """
    rows = basis[list(actuated)]
    _, sigma, vt = np.linalg.svd(rows, full_matrices=True)
    rank = int(np.sum(sigma > tol))
    return basis @ vt[rank:].T


def parse_joint_set(table: SchemeTable, text: str, joint_names: Sequence[str] | None = None) -> Scheme | ActuatedSet:
    """What a set_scheme request or an ``actuation_scheme`` mask names: a 4-joint :class:`Scheme`
    (a mask with 4 ones, a Table 2 number, 4 joint names) or, with 5 to 10 joints, an
    :class:`ActuatedSet`.

    Args:
        table: Table 2 (its numbers name 4-joint schemes only).
        text: a mask ("11100-10100"), a Table 2 number or comma-separated joint names.
        joint_names: the 10 joint names, for the names form.

    Returns:
        A Scheme when 4 joints are named, an ActuatedSet otherwise; SchemeError (one line
        saying what is wrong) when the text names no set of 4 to 10 joints.
    """
    stripped = text.strip()
    if _MASK.match(stripped) or "," in stripped:
        actuated = parse_actuated(stripped, joint_names)
        return actuated.as_scheme() if actuated.k == N_ACTUATED else actuated
    return table.parse(stripped, joint_names)  # a number, one name, or an error in Table 2's words


def motor_count(joint_set: JointSet) -> int:
    """The number of actuated joints (4 for a Scheme)."""
    return len(joint_set.joints)


def table_number(table: SchemeTable, joint_set: JointSet) -> int:
    """Table 2's number of a 4-joint scheme; 0 for a redundant set (Table 2 numbers none)."""
    return table.number(joint_set) if isinstance(joint_set, Scheme) else 0


def contained_admissible(joint_set: JointSet, admissible: Iterable[Scheme]) -> list[Scheme]:
    """The admissible 4-joint schemes made of the set's joints (the set itself for a Scheme).

    A set of k >= 4 joints is admissible (rank(N_A) = 4 at generic configurations) exactly
    when this is not empty (:mod:`actuation_census`).
    """
    admissible = set(admissible)
    members = [joint_set] if isinstance(joint_set, Scheme) else ActuatedSet.of(joint_set).minimal_schemes()
    return [m for m in members if m in admissible]


def regular_minimal(joint_set: JointSet, admissible: Iterable[Scheme], sigma: Callable[[Scheme], float]) -> Scheme:
    """A 4-joint scheme to solve the closure with, for any actuated set.

    Args:
        joint_set: a Scheme (returned as is) or an ActuatedSet.
        admissible: the admissible 4-joint schemes.
        sigma: the singularity margin of a 4-joint scheme at the configuration of interest.

    Returns:
        The contained admissible scheme with the largest ``sigma`` (ties: the first in
        lexicographic order); SchemeError when the set contains none (it is inadmissible).
    """
    if isinstance(joint_set, Scheme):
        return joint_set
    members = contained_admissible(joint_set, admissible)
    if not members:
        raise SchemeError(f"{joint_set} contains no admissible 4-joint scheme: it is inadmissible")
    margins = [sigma(m) for m in members]
    return members[int(np.argmax(margins))]
