"""Closed-loop inverse dynamic model, CLIDM (eq. 44-47), for any admissible scheme.

Where the tree is cut: the tree is the two serial arms from frame 0 with the object's
inertia on link 5, cut at the left hand's grasp (frame 10 held to frame 11 by a 6-D
constraint), not at joint 10 as in the paper. Every joint, joint 10 included, is a tree
joint, so a scheme that actuates joint 10 is no special case. The result does not depend
on the cut: by virtual work, tau_act . dq_act = Gamma . dq for every motion compatible with
the closure, dq = [I; W] dq_act, because the constraint forces do no work on such motions;
so tau_act = Gamma_act + W^T Gamma_dep whichever tree the motion is expressed in, and
W = d q_dep / d q_act is a property of the closed chain, not of the tree.

Gamma is Pinocchio's RNEA of the tree with the accelerations of all 10 joints, gravity
along -z0. W comes from a linear solve (never a pseudo-inverse). Optional viscous and
Coulomb friction on the passive joints: their torque -f(qd_dep) enters as
tau_act = Gamma_act + W^T (Gamma_dep + f(qd_dep)).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.closure.closure import SINGULAR_SIGMA, ClosedChain, dependent_sigma
from nao_coop_kinematics.closure.linalg import solve
from nao_coop_kinematics.schemes import Scheme

NEAR_SINGULAR_SIGMA = 1e-3


class DynamicsStatus(StrEnum):
    """The outcome of an inverse-dynamics evaluation."""

    OK = "ok"
    NEAR_SINGULAR = "near_singular"  # computed, but the torques grow without bound towards a singularity
    SINGULAR = "singular"  # W does not exist: no finite torque


@dataclass(frozen=True)
class PassiveFriction:
    """Friction of the joints made passive: tau = -(viscous qd + coulomb sign(qd))."""

    viscous: float = 0.0
    coulomb: float = 0.0

    @property
    def active(self) -> bool:
        return self.viscous != 0.0 or self.coulomb != 0.0

    def torque(self, qd: np.ndarray) -> np.ndarray:
        return -(self.viscous * qd + self.coulomb * np.sign(qd))


def closed_loop_torques(
    gamma: np.ndarray, w: np.ndarray, scheme: Scheme, qd: np.ndarray, friction: PassiveFriction
) -> np.ndarray:
    """Eq. 47 from the tree's torques: tau_act = Gamma_act + W^T (Gamma_dep + f(qd_dep)).

    The one CLIDM step shared by :meth:`ClosedLoopDynamics.inverse` and the study's
    fused per-sample evaluation (trajectory.PathEvaluator).

    Args:
        gamma: the tree's inverse dynamics Gamma (10).
        w: W = d q_dep / d q_act (6x4).
        scheme: the actuation scheme.
        qd: all 10 joint rates (friction acts on the dependent ones).
        friction: friction of the passive joints.

    Returns:
        tau (10), zero on the passive joints.
    """
    act, dep = scheme.actuated, scheme.dependent
    gamma_dep = gamma[dep]
    if friction.active:
        gamma_dep = gamma_dep - friction.torque(qd[dep])
    tau = np.zeros(10)
    tau[act] = gamma[act] + w.T @ gamma_dep
    return tau


@dataclass(frozen=True)
class ClidmResult:
    """tau: 10 values, zero on the passive joints (NaN everywhere when singular).
    status: "ok", "near_singular" (computed, but J_s,dep is close to singular and the
    torques grow without bound towards it) or "singular" (W does not exist)."""

    tau: np.ndarray
    status: str
    min_sigma: float
    gamma_tree: np.ndarray


class ClosedLoopDynamics:
    """CLIDM of a grasped model (object inertia on link 5, frame ``mdh_11``)."""

    def __init__(
        self,
        model: pin.Model,
        friction: PassiveFriction | None = None,
        near_singular_sigma: float = NEAR_SINGULAR_SIGMA,
    ):
        self.model = model
        self.data = model.createData()
        self.chain = ClosedChain(model)
        self.friction = friction or PassiveFriction()
        self.near_singular_sigma = near_singular_sigma

    def tree_torques(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        """Gamma_tr of eq. 45: the tree's inverse dynamics (RNEA), gravity included."""
        return pin.rnea(self.model, self.data, q, qd, qdd).copy()

    def inverse(
        self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, scheme: Scheme, extra: np.ndarray | None = None
    ) -> ClidmResult:
        """Eq. 44-47 at a closed state (q, qd, qdd of all 10 joints, consistent with the closure);
        ``extra``: torques added to the tree's before the projection (10; a friction feed-forward)."""
        act, dep = scheme.actuated, scheme.dependent
        constraint = self.chain.constraint_jacobian(q)
        sigma = dependent_sigma(constraint, dep)
        gamma = self.tree_torques(q, qd, qdd)
        if extra is not None:
            gamma = gamma + extra
        if sigma < SINGULAR_SIGMA:
            return ClidmResult(
                tau=np.full(10, np.nan), status=DynamicsStatus.SINGULAR, min_sigma=sigma, gamma_tree=gamma
            )
        w = -solve(constraint[:, dep], constraint[:, act])
        tau = closed_loop_torques(gamma, w, scheme, qd, self.friction)
        status = DynamicsStatus.NEAR_SINGULAR if sigma < self.near_singular_sigma else DynamicsStatus.OK
        return ClidmResult(tau=tau, status=status, min_sigma=sigma, gamma_tree=gamma)

    def inverse_from_actuated(
        self, q: np.ndarray, qd_act: np.ndarray, qdd_act: np.ndarray, scheme: Scheme
    ) -> tuple[np.ndarray, np.ndarray, ClidmResult]:
        """Complete the dependent rates by closure (eq. 9-11), then the CLIDM.
        Returns (qd, qdd, result); raises ClosureError at a singularity."""
        qd = self.chain.velocities(q, scheme, qd_act)
        qdd = self.chain.accelerations(q, qd, scheme, qdd_act)
        return qd, qdd, self.inverse(q, qd, qdd, scheme)
