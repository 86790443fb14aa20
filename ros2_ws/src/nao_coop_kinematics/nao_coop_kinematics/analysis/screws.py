"""Screw theory of the closed chain (Sections 3-5): twists, reciprocal wrenches, motion type.

Screws are in the paper's convention (eq. 16-18), expressed in the frame F_obj whose origin
is the object's (frame 10 = frame 11) and whose axes are those of frame 0:
``$ = [s; r_p x s]`` for a zero-pitch screw through the point r_p (relative to the origin),
``[0; s]`` for an infinite-pitch one. A twist is [omega; v_O], a wrench [f; m_O], and two
screws are reciprocal when ``(Delta $1)^T $2 = 0`` with ``Delta = [[0, I], [I, 0]]`` (eq. 19).

Reciprocal systems are computed as null spaces (not the hand-derived formulas of eq.
24-28), so they hold for any two arms. Numerics: moments and linear velocities are
divided by a characteristic length (``LENGTH_SCALE``, the forearm length order) before
ranks and singular values are taken, so that the figures do not depend on the unit of
length. Pure: takes joint axes and points as arrays.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from nao_coop_kinematics.model.units import LENGTH_SCALE

ARM = 5
RANK_TOL = 1e-8

DELTA = np.block([[np.zeros((3, 3)), np.eye(3)], [np.eye(3), np.zeros((3, 3))]])


def zero_pitch(direction: np.ndarray, point: np.ndarray) -> np.ndarray:
    """Eq. 17: the unit zero-pitch screw along ``direction`` through ``point``."""
    s = np.asarray(direction, float) / np.linalg.norm(direction)
    return np.concatenate([s, np.cross(point, s)])


def scale(screws: np.ndarray) -> np.ndarray:
    """Divide the second (moment or linear-velocity) rows by LENGTH_SCALE."""
    out = np.array(screws, dtype=float, copy=True)
    out[3:] /= LENGTH_SCALE
    return out


def unscale(screws: np.ndarray) -> np.ndarray:
    out = np.array(screws, dtype=float, copy=True)
    out[3:] *= LENGTH_SCALE
    return out


def null_space(matrix: np.ndarray, tol: float = RANK_TOL) -> np.ndarray:
    """Orthonormal basis (columns) of the null space of ``matrix``, relative tolerance."""
    _, sigma, vt = np.linalg.svd(matrix)
    largest = sigma[0] if sigma.size else 1.0
    rank = int(np.sum(sigma > tol * max(largest, 1.0)))
    return vt[rank:].T


def rank(screws: np.ndarray, tol: float = RANK_TOL) -> int:
    """Rank of a set of screws (columns), after scaling and normalising each column."""
    if screws.size == 0:
        return 0
    columns = scale(screws)
    norms = np.linalg.norm(columns, axis=0)
    columns = columns[:, norms > 0] / norms[norms > 0]
    if columns.size == 0:
        return 0
    return int(np.sum(np.linalg.svd(columns, compute_uv=False) > tol))


def smallest_singular_value(screws: np.ndarray) -> float:
    """Of the scaled, column-normalised screw matrix: 0 when the system degenerates."""
    columns = scale(screws)
    columns = columns / np.linalg.norm(columns, axis=0)
    return float(np.linalg.svd(columns, compute_uv=False)[-1])


def reciprocal(screws: np.ndarray, tol: float = RANK_TOL) -> np.ndarray:
    """Basis (columns) of the screws reciprocal to all the given ones (eq. 19).

    Computed in scaled coordinates (reciprocity is invariant under the scaling pair) and
    returned unscaled, each column of unit norm in scaled coordinates.
    """
    scaled = scale(screws)
    # reciprocity in scaled coordinates: (Delta x)^T s = 0 for every column s
    basis = null_space((DELTA @ scaled).T, tol)
    return unscale(basis)


@dataclass(frozen=True)
class ScrewSystem:
    """The screws of the chain at one configuration, in F_obj."""

    twists: np.ndarray  # (6, 10): the zero-pitch twist of each joint, eq. 20-21
    points: dict[str, np.ndarray]  # A1, B1, A2, B2 relative to the object origin

    def arm_twists(self, arm: int) -> np.ndarray:
        return self.twists[:, arm * ARM : (arm + 1) * ARM]

    def constraint_wrenches(self, arm: int) -> np.ndarray:
        """W_c of one arm (eq. 22-25): the wrenches reciprocal to all its twists.
        One column away from arm singularities, more at them."""
        return reciprocal(self.arm_twists(arm))

    def all_constraint_wrenches(self) -> np.ndarray:
        """W^c (eq. 26), with the extra wrenches of arm singularities (eq. 42-43)."""
        return np.hstack([self.constraint_wrenches(0), self.constraint_wrenches(1)])

    def actuation_wrench(self, joint: int) -> np.ndarray:
        """Eq. 27-28: the wrench reciprocal to every twist of the joint's arm but its own.

        That set is 2-dimensional (it contains the arm's constraint wrench); the member
        that does work on the joint's own twist is returned: the projection of Delta t_j
        onto it, unit norm in scaled coordinates.
        """
        arm = joint // ARM
        others = [j for j in range(arm * ARM, (arm + 1) * ARM) if j != joint]
        basis = scale(reciprocal(self.twists[:, others]))
        own = scale(self.twists[:, [joint]])
        # work of each basis wrench on the own twist, in scaled coordinates
        work = basis.T @ DELTA @ own
        wrench = basis @ work
        norm = np.linalg.norm(wrench)
        if norm < RANK_TOL:
            return np.zeros(6)
        return unscale(wrench / norm)[:, 0]

    def global_wrenches(self, actuated: tuple[int, ...]) -> np.ndarray:
        """W (eq. 30): the constraint wrenches and the actuation wrenches of a scheme."""
        actuation = np.column_stack([self.actuation_wrench(j) for j in actuated])
        return np.hstack([self.all_constraint_wrenches(), actuation])

    def object_twists(self) -> np.ndarray:
        """The object's instantaneous motions: twists reciprocal to all constraint wrenches
        (equivalently, the intersection of the two arms' twist systems, Section 3.2)."""
        return reciprocal(self.all_constraint_wrenches())


def screw_system(
    axes: np.ndarray, points: np.ndarray, origin: np.ndarray, named_points: dict[str, np.ndarray]
) -> ScrewSystem:
    """Build the twists from the 10 joint axes (rows, unit) and a point on each (rows),
    all in frame 0, with F_obj at ``origin``."""
    twists = np.column_stack([zero_pitch(axis, point - origin) for axis, point in zip(axes, points)])
    return ScrewSystem(twists=twists, points={k: v - origin for k, v in named_points.items()})


def motion_type(object_twists: np.ndarray, tol: float = 1e-7) -> str:
    """ "kTmR": k independent pure translations in the object's twist space, m rotations.

    2T2R when the two constraint forces are parallel, 1T3R when they intersect or are
    skew (Section 5), 1T2R or 0T3R at the constraint singularity (eq. 41-43).
    """
    dimension = object_twists.shape[1]
    if dimension == 0:
        return "0T0R"
    angular = object_twists[:3, :]
    rotations = int(np.sum(np.linalg.svd(angular, compute_uv=False) > tol)) if angular.size else 0
    return f"{dimension - rotations}T{rotations}R"


def constraint_force_geometry(wrenches: np.ndarray, tol: float = 1e-7) -> str:
    """How the two constraint forces (two zero-pitch wrench columns) lie:
    "parallel", "intersecting" or "skew"; "degenerate" for any other number of wrenches."""
    if wrenches.shape[1] != 2:
        return "degenerate"
    (f1, m1), (f2, m2) = (np.split(wrenches[:, k], 2) for k in range(2))
    if np.linalg.norm(np.cross(f1, f2)) < tol * np.linalg.norm(f1) * np.linalg.norm(f2):
        return "parallel"
    # two lines intersect iff their mutual moment f1.m2 + f2.m1 vanishes
    mutual = (f1 @ m2 + f2 @ m1) / (np.linalg.norm(f1) * np.linalg.norm(f2))
    return "intersecting" if abs(mutual) < tol else "skew"


@dataclass(frozen=True)
class ScrewAxis:
    """The axis of a twist: direction, a point on it, pitch (inf for a translation)."""

    direction: np.ndarray
    point: np.ndarray
    pitch: float


def twist_axis(twist: np.ndarray) -> ScrewAxis:
    omega, v = twist[:3], twist[3:]
    w2 = float(omega @ omega)
    if w2 < 1e-20:
        return ScrewAxis(direction=v / np.linalg.norm(v), point=np.zeros(3), pitch=float("inf"))
    # v_O = r_p x omega + h omega for a screw through r_p: r_p = omega x v_O / |omega|^2
    return ScrewAxis(direction=omega / np.sqrt(w2), point=np.cross(omega, v) / w2, pitch=float(omega @ v) / w2)


def describe_free_motion(twists: np.ndarray, points: dict[str, np.ndarray], tol: float = 1e-6) -> str:
    """Name the free motions (columns of ``twists``) by the named points their axes pass
    through, e.g. "free rotation about A1A2"."""
    if twists.shape[1] == 0:
        return ""
    descriptions = []
    if twists.shape[1] > 1:
        return f"{twists.shape[1]} free motions"
    axis = twist_axis(twists[:, 0])
    if np.isinf(axis.pitch):
        return f"free translation along {np.round(axis.direction, 3).tolist()}"
    on_axis = [name for name, p in points.items() if np.linalg.norm(np.cross(p - axis.point, axis.direction)) < tol]
    kind = "rotation" if abs(axis.pitch) < tol else f"screw motion (pitch {axis.pitch:.3g} m)"
    if len(on_axis) >= 2:
        descriptions.append(f"free {kind} about {''.join(on_axis)}")
    elif on_axis:
        descriptions.append(
            f"free {kind} about an axis through {on_axis[0]} along {np.round(axis.direction, 3).tolist()}"
        )
    else:
        descriptions.append(
            f"free {kind} about the axis through {np.round(axis.point, 4).tolist()} "
            f"along {np.round(axis.direction, 3).tolist()}"
        )
    return "; ".join(descriptions)
