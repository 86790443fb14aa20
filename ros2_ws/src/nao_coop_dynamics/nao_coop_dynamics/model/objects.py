"""Random grasped objects (Appendix C): a solid box with random mass, sides, orientation,
its centre of mass on the segment between the hands, grasped at a random configuration."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.model.model import LEFT_HAND_JOINT, RIGHT_HAND_JOINT, GraspedObject


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    """Uniform on SO(3): a normalised Gaussian quaternion."""
    x, y, z, w = rng.normal(size=4) / 1.0
    quaternion = pin.Quaternion(w, x, y, z)
    quaternion.normalize()
    return quaternion.toRotationMatrix()


def box_inertia(mass: float, sides: np.ndarray) -> np.ndarray:
    """Inertia of a solid box about its centre, in its own axes."""
    a, b, c = sides
    return mass / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])


def random_object(
    model: pin.Model,
    q_grasp: np.ndarray,
    mass_range: tuple[float, float],
    side_range: tuple[float, float],
    rng: np.random.Generator,
) -> GraspedObject:
    """The object in frame 5 at the grasp: its centre of mass uniform on the segment from
    the right hand (frame 5 origin) to the left hand (frame 10 origin)."""
    data = model.createData()
    pin.forwardKinematics(model, data, q_grasp)
    right, left = data.oMi[RIGHT_HAND_JOINT], data.oMi[LEFT_HAND_JOINT]
    mass = rng.uniform(*mass_range)
    sides = rng.uniform(*side_range, size=3)
    orientation = random_rotation(rng)
    fraction = rng.uniform()
    com_world = right.translation + fraction * (left.translation - right.translation)
    rotation_5 = right.rotation.T @ orientation  # box axes seen from frame 5
    return GraspedObject(
        mass=float(mass), com=right.actInv(com_world), inertia_com=rotation_5 @ box_inertia(mass, sides) @ rotation_5.T
    )


def box_object(model: pin.Model, q_grasp: np.ndarray, mass: float, sides: np.ndarray) -> GraspedObject:
    """A box held between the hands: its centre midway between them, its axes those of frame 5."""
    data = model.createData()
    pin.forwardKinematics(model, data, q_grasp)
    right, left = data.oMi[RIGHT_HAND_JOINT], data.oMi[LEFT_HAND_JOINT]
    centre = 0.5 * (right.translation + left.translation)
    return GraspedObject(mass=float(mass), com=right.actInv(centre), inertia_com=box_inertia(mass, np.asarray(sides)))
