"""The held object as a viewer draws it: a box from one grasp point to the other, so that both
hands visibly hold it. Only a picture: the object's inertia stays its own (a box of its sides,
or a description's inertia), as a URDF's visual and inertial differ. Pure.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

CROSS_FRACTION = 0.2  # of the span: the cross-section when the inertia gives none


@dataclass(frozen=True)
class SpanBox:
    """A box spanning two points: its 4x4 pose (centre; x from the first point to the second)
    in the frame the points were given in, and its sides (length along x, then y, z) [m]."""

    pose: np.ndarray
    sides: np.ndarray

    def corners(self) -> np.ndarray:
        """The 8 corners, in the points' frame, (8, 3)."""
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
        return (0.5 * signs * self.sides) @ self.pose[:3, :3].T + self.pose[:3, 3]


def cross_section(inertial_sides: Sequence[float] | None, length: float) -> tuple[float, float]:
    """The span's width and height: the two smaller sides of the object's inertial box, each at
    most the span's length, or ``CROSS_FRACTION`` of the length when it has none (no mass, or
    an inertia no box has).

    Args:
        inertial_sides: the 3 sides of the box of the object's inertia [m], or None.
        length: the distance between the grasp points [m].
    """
    if inertial_sides is None or not np.all(np.isfinite(inertial_sides)) or min(inertial_sides) <= 0.0:
        return CROSS_FRACTION * length, CROSS_FRACTION * length
    small = sorted(float(s) for s in inertial_sides)[:2]
    return min(small[0], length), min(small[1], length)


def span_box(a: np.ndarray, b: np.ndarray, cross: tuple[float, float]) -> SpanBox:
    """The box from point ``a`` to point ``b``: its end faces centred on them.

    Args:
        a, b: the two grasp points, in one frame [m].
        cross: its width (along y) and height (along z) [m].

    Returns:
        The box, its y axis the one of the frame's axes least along ``b - a`` made orthogonal
        (a fixed choice: the same points give the same box).
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    along = b - a
    length = float(np.linalg.norm(along))
    if not np.isfinite(length) or length <= 1e-9:
        raise ValueError(f"the grasp points coincide or are not finite ({a.tolist()}, {b.tolist()}): no span")
    x = along / length
    seed = np.eye(3)[int(np.argmin(np.abs(x)))]
    y = seed - x * (seed @ x)
    y /= np.linalg.norm(y)
    pose = np.eye(4)
    pose[:3, :3] = np.column_stack([x, y, np.cross(x, y)])
    pose[:3, 3] = 0.5 * (a + b)
    return SpanBox(pose, np.array([length, float(cross[0]), float(cross[1])]))


def inertia_sides(spec) -> np.ndarray | None:
    """The sides of the box of uniform density with an object's mass and inertia, along its
    principal axes [m], or None when no box has that inertia (no mass, or principal moments
    breaking the triangle inequality, as a point mass's).

    Args:
        spec: the object (``robot_description.ObjectSpec``: ``mass``, ``inertia`` 3x3).
    """
    if spec.mass <= 0:
        return None
    moments = np.linalg.eigvalsh(spec.inertia)
    # a box of sides a: I_i = m (a_j^2 + a_k^2) / 12, so a_i^2 = 6 (I_j + I_k - I_i) / m
    squares = 6.0 * (moments.sum() - 2.0 * moments) / spec.mass
    return None if np.any(squares <= 1e-12) else np.sqrt(squares)


def pair_span(spec, first_tip: np.ndarray, grasp: np.ndarray) -> SpanBox | None:
    """A described pair's object as drawn: the box from the first tip to the grasp frame (both
    rigid on the object), its cross-section from :func:`inertia_sides`; None when the two
    coincide (nothing to span: the caller draws the object's frame).

    Args:
        spec: the description's object. first_tip, grasp: the two points, in one frame [m].
    """
    length = float(np.linalg.norm(np.asarray(grasp, float) - np.asarray(first_tip, float)))
    try:
        return span_box(first_tip, grasp, cross_section(inertia_sides(spec), length))
    except ValueError:
        return None
