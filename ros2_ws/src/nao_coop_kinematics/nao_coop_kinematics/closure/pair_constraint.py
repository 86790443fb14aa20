"""The loop-closure constraint of any described pair (model/arm_pair.py): eq. 7's J_s for N joints.

The loop is closed when the frame ``grasp_second`` (on the first tip) coincides with the second
tip. Its Jacobian, in the description's joint order, is J_c = J_second - J_grasp: both twists
in world axes at their common origin, Pinocchio's [linear; angular]. At a random configuration
the grasp is taken where the second tip is (a random object, as the census does for NAO), so
J_grasp is the first tip's body twist moved to the second tip's origin.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.model.arm_pair import ArmPair

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
RANK_GAP = 1e6  # a ratio of consecutive singular values this large splits the rank
RANK_TOL = 1e-9  # singular values below this share of the largest are zero


def skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def frame_jacobian(pair: ArmPair, data: pin.Data, frame: int, model: pin.Model | None = None) -> np.ndarray:
    """A frame's 6xN Jacobian in world axes at its origin, description order (kinematics computed
    on ``data``, of ``model``: the pair's unless another grasp of it is given)."""
    return pin.getFrameJacobian(model if model is not None else pair.model, data, frame, LWA)[:, pair.v_index]


def constraint_jacobian(pair: ArmPair, data: pin.Data, q: np.ndarray) -> np.ndarray:
    """J_c at ``q`` (description order) for the object closed there (module docstring).

    Args:
        pair: the arms.
        data: the model's data (overwritten).
        q: the configuration [rad], description order.

    Returns:
        J_c, 6xN: a joint-rate vector keeps the loop closed iff J_c qd = 0.
    """
    pin.computeJointJacobians(pair.model, data, pair.to_pinocchio(q))
    pin.updateFramePlacements(pair.model, data)
    first, second = pair.tip_frames
    j_first, j_second = frame_jacobian(pair, data, first), frame_jacobian(pair, data, second)
    offset = data.oMf[second].translation - data.oMf[first].translation
    moved = j_first.copy()
    moved[:3] -= skew(offset) @ j_first[3:]  # v at the second tip's origin: v1 + w1 x offset
    return j_second - moved


def scaled(jacobian: np.ndarray, length_scale: float) -> np.ndarray:
    """The linear rows divided by the characteristic length: unit-free, for rank tests."""
    out = jacobian.copy()
    out[:3] /= length_scale
    return out


def random_configuration(pair: ArmPair, rng: np.random.Generator) -> np.ndarray:
    """A configuration uniform within the joint limits, description order."""
    return rng.uniform(pair.lower, pair.upper)


def numeric_rank(sigmas: np.ndarray) -> int:
    """The rank at the largest gap of the (descending) singular values."""
    if sigmas.size == 0 or sigmas[0] <= 0.0:
        return 0
    keep = sigmas > RANK_TOL * sigmas[0]
    rank = int(np.sum(keep))
    ratios = sigmas[:-1] / np.maximum(sigmas[1:], 1e-300)
    gaps = np.nonzero(ratios >= RANK_GAP)[0]
    return min(rank, int(gaps[0]) + 1) if gaps.size else rank


def motion_basis(pair: ArmPair, data: pin.Data, q: np.ndarray, m: int) -> np.ndarray | None:
    """N at ``q``: an orthonormal basis (N x m) of the joint rates that keep the loop closed.

    Args:
        pair: the arms.
        data: the model's data (overwritten).
        q: a closed configuration [rad], description order.
        m: the mobility.

    Returns:
        N, or None where J_c's rank is not N - m (a special configuration).
    """
    # scaling J_c's linear rows leaves its null space as it is; it makes the rank test unit-free
    _, sigmas, vt = np.linalg.svd(scaled(constraint_jacobian(pair, data, q), pair.length_scale))
    if numeric_rank(sigmas) != pair.n - m:
        return None
    return vt[-m:].T.copy()


def motion_bases(pair: ArmPair, data: pin.Data, qs, m: int) -> np.ndarray | None:
    """:func:`motion_basis` at every configuration of ``qs``, the SVDs in one batched call
    (a reference ahead: per call, numpy's overhead was most of the cost).

    Returns:
        N stacked, (T, N, m), or None where J_c's rank is not N - m at one of them.
    """
    jacobians = np.stack([scaled(constraint_jacobian(pair, data, q), pair.length_scale) for q in qs])
    _, sigmas, vt = np.linalg.svd(jacobians)
    if any(numeric_rank(s) != pair.n - m for s in sigmas):
        return None
    return np.transpose(vt[:, -m:, :], (0, 2, 1)).copy()
