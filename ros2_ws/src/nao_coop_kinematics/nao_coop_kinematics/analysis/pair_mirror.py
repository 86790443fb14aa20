"""Whether a described pair's two arms are each other's image (model/arm_pair.py): NAO's left and
right arms through its sagittal plane, Baxter's, two equal arms facing each other.

The arms are images when one isometry T of the base frame (a reflection or a rotation) takes
the first arm at any configuration q1 onto the second at q2 = s * q1, joint by joint (signs s
per joint: a mirrored axis may turn the other way), with the links' masses equal and gravity
kept (T g = g). Found, not assumed: for every sign vector, T from the points of a random
configuration (the joint origins, the links' centres of mass and the tip; the best orthogonal
fit, reflections allowed), with each joint's axis taken onto its image's line, then checked at
two more. A frame's own axes are not compared: a reflection turns a right-handed frame into a
left-handed one. The grasp is no part of it: the
census closes the loop at random grasps (analysis/pair_census.py), so under such a symmetry a
scheme and its image, each joint for its image, get the same verdict
(tests/kinematics/test_pair_mirror.py checks it on every shipped robot found symmetric).
Pure.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.model.arm_pair import ArmPair

TOLERANCE = 1e-9  # [relative to the points' spread] a fit worse than this: not an image
MOST_JOINTS = 10  # per arm: 2^10 sign vectors at most


@dataclass(frozen=True)
class PairMirror:
    """The arms' symmetry: joint k of the first arm is joint ``n_first + k`` of the second.

    n_first: the joints of each arm. signs: q2_k = signs_k q1_k. transform: T, 4x4, the base
    frame's isometry taking the first arm onto the second (det of its rotation -1: a reflection).
    """

    n_first: int
    signs: np.ndarray
    transform: np.ndarray

    def joint(self, j: int) -> int:
        """The image of joint ``j`` (description order)."""
        return j + self.n_first if j < self.n_first else j - self.n_first

    def scheme(self, joints) -> tuple[int, ...]:
        """The image of a set of joints, sorted."""
        return tuple(sorted(self.joint(int(j)) for j in joints))


def _points(pair: ArmPair, model: pin.Model, data: pin.Data, q: np.ndarray) -> tuple[tuple, tuple]:
    """Each arm's points at ``q`` (description order: joint origins, link centres of mass, the
    tip; (k, 3)) and joint axes ((n, 3), unit), in the base frame."""
    pin.computeJointJacobians(model, data, pair.to_pinocchio(q))
    pin.updateFramePlacements(model, data)
    out = []
    for arm, tip in zip(pair.arms, pair.tip_frames):
        ids = [model.getJointId(pair.joint_names[j]) for j in arm]
        origins = [data.oMi[i].translation for i in ids]
        masses = [data.oMi[i].act(model.inertias[i].lever) for i in ids]
        axes = [data.J[3:, pair.v_index[j]] for j in arm]  # world axes (Pinocchio's columns)
        out.append((np.array([*origins, *masses, data.oMf[tip].translation]), np.array(axes)))
    return out[0], out[1]


def _fit(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, float]:
    """The orthogonal map (reflections allowed) and translation taking ``a`` nearest onto ``b``,
    as a 4x4, and the largest distance left."""
    ca, cb = a.mean(axis=0), b.mean(axis=0)
    u, _, vt = np.linalg.svd((b - cb).T @ (a - ca))
    rotation = u @ vt
    transform = np.eye(4)
    transform[:3, :3], transform[:3, 3] = rotation, cb - rotation @ ca
    return transform, float(np.abs((a - ca) @ rotation.T + cb - b).max())


def pair_mirror(pair: ArmPair, seed: int = 0) -> PairMirror | None:
    """The arms' symmetry (module docstring), or None when they are not each other's image.

    Args:
        pair: the described pair.
        seed: the random configurations it is found and checked at.
    """
    n1 = pair.n_first
    if pair.n - n1 != n1 or n1 > MOST_JOINTS:
        return None
    model = pair.bare  # the object's inertia rides on the first tip alone
    first = [model.getJointId(pair.joint_names[j]) for j in pair.arms[0]]
    second = [model.getJointId(pair.joint_names[j]) for j in pair.arms[1]]
    if not np.allclose([model.inertias[i].mass for i in first], [model.inertias[i].mass for i in second]):
        return None
    data, rng = model.createData(), np.random.default_rng(seed)
    samples = [rng.uniform(pair.lower[:n1], pair.upper[:n1]) for _ in range(3)]
    spread = max(pair.length_scale, 1e-3)
    for signs in itertools.product((1.0, -1.0), repeat=n1):
        s = np.array(signs)
        transform, worst = None, 0.0
        for q1 in samples:
            (a, axes_a), (b, axes_b) = _points(pair, model, data, np.concatenate([q1, s * q1]))
            if transform is None:
                transform, worst = _fit(a, b)
            else:
                worst = float(np.abs(a @ transform[:3, :3].T + transform[:3, 3] - b).max())
            # each axis onto its image's line (either way along it)
            turned = np.abs(np.abs(np.sum((axes_a @ transform[:3, :3].T) * axes_b, axis=1)) - 1.0).max()
            if worst > TOLERANCE * spread * 1e3 or turned > 1e-9:  # the points' scale: about 10 length scales
                break
        else:
            gravity = np.asarray(pair.reduced.gravity, float)
            if np.allclose(transform[:3, :3] @ gravity, gravity, atol=1e-9 * max(1.0, np.linalg.norm(gravity))):
                return PairMirror(n1, s, transform)
    return None
