"""The generalized CLIDM: any k >= 4 actuated joints, with the internal wrench on the object.

N (10x4, orthonormal) spans the admissible motions, J_s N = 0. By virtual work on every
admissible motion dq = N dv (the cut's constraint wrench does no work on them):

    N_A^T tau_A = N^T (Gamma_tree - tau_f)

with Gamma_tree the tree's RNEA at (q, qd, qdd) and tau_f the passive joints' friction torque
(as in :mod:`clidm`). For k = 4, N_A is invertible where J_s,dep is, and with the basis
N = [I; W] this is eq. 44-47 exactly. For k > 4 the k - 4 remaining directions are internal;
:mod:`torque_distribution` chooses among them (its compiled twin,
:mod:`torque_distribution_kernel`, runs here). The constraint wrench at the cut and both
hands' wrenches on the object follow (:mod:`internal_wrench`).

One call per control cycle: :meth:`RedundantDynamics.inverse` takes the closed state and an
actuated set and returns the k torques, the singularity margin (smallest singular value of
N_A, unit-free), the distribution's status and the hands' wrenches.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from nao_coop_dynamics.distribution.torque_distribution import INFEASIBLE, Distribution, InternalModel
from nao_coop_dynamics.distribution.torque_distribution_kernel import distribute
from nao_coop_dynamics.model.clidm import NEAR_SINGULAR_SIGMA, PassiveFriction
from nao_coop_dynamics.model.internal_wrench import (
    HandWrenches,
    cut_to_left_wrench,
    decompose,
    internal_wrench_map,
    multiplier_map,
    object_rotation6,
    object_wrench,
)
from nao_coop_kinematics.actuation import ActuatedSet, motion_basis
from nao_coop_kinematics.closure.closure import SINGULAR_SIGMA, ClosedChain
from nao_coop_kinematics.closure.linalg import singular_values
from nao_coop_kinematics.model.model import GraspedObject
from nao_coop_kinematics.schemes import Scheme


@dataclass(frozen=True)
class DistributionSettings:
    """How the k - 4 internal directions are used (ignored for k = 4).

    weights: (k,) positive, power loss tau^T diag(weights) tau (None: eq. 48, unweighted);
    peak: (10,) torque bounds |tau_j| <= peak_j on the actuated joints (None: unbounded);
    internal_target: (6,) the internal wrench wanted, object frame (None: no target).
    """

    weights: np.ndarray | None = None
    peak: np.ndarray | None = None
    internal_target: np.ndarray | None = None


@dataclass(frozen=True)
class RedundantResult:
    """tau: 10 values, zero on the passive joints (NaN when singular).

    status: "ok", "near_singular" or "singular" (rank(N_A) < 4: the motors cannot serve the
    motion); distribution: "ok", "bounded" (a torque bound is active), "infeasible" (no
    torques within the bounds; the unbounded ones are returned) or "singular".
    min_sigma: smallest singular value of N_A, N orthonormal (unit-free, in [0, 1]).
    generalized_force: N^T (Gamma - tau_f), in the basis ``basis``.
    wrenches: both hands' wrenches on the object (NaN when singular).
    target_missing: the internal-wrench target minus the internal wrench reached (None
    without a target).
    """

    tau: np.ndarray
    status: str
    distribution: str
    min_sigma: float
    gamma_tree: np.ndarray
    basis: np.ndarray
    generalized_force: np.ndarray
    multipliers: np.ndarray
    wrenches: HandWrenches
    target_missing: np.ndarray | None = field(default=None)


class RedundantDynamics:
    """Generalized CLIDM of a grasped model (object inertia on link 5, frame ``mdh_11``).

    Args:
        model: the grasped model (:func:`model.with_grasp`).
        grasped: the object held (for the right hand's wrench); None: massless.
        friction: passive-joint friction, as in :class:`clidm.ClosedLoopDynamics`.
        near_singular_sigma: below this margin the status is "near_singular".
    """

    def __init__(
        self,
        model: pin.Model,
        grasped: GraspedObject | None = None,
        friction: PassiveFriction | None = None,
        near_singular_sigma: float = NEAR_SINGULAR_SIGMA,
    ):
        self.model = model
        self.data = model.createData()
        self.chain = ClosedChain(model)
        self.grasped = grasped
        self.friction = friction or PassiveFriction()
        self.near_singular_sigma = near_singular_sigma

    def generalized(self, qd: np.ndarray, gamma: np.ndarray, actuated: ActuatedSet) -> np.ndarray:
        """Gamma - tau_f: the tree's torques with the passive joints' friction taken out."""
        out = np.array(gamma, dtype=float, copy=True)
        if self.friction.active:
            passive = actuated.passive
            out[passive] -= self.friction.torque(np.asarray(qd)[passive])
        return out

    def inverse(
        self,
        q: np.ndarray,
        qd: np.ndarray,
        qdd: np.ndarray,
        scheme: Scheme | ActuatedSet,
        settings: DistributionSettings | None = None,
    ) -> RedundantResult:
        """Torques of the k actuated joints at a closed state (q, qd, qdd of all 10 joints).

        Args:
            q, qd, qdd: a closed state (the rates consistent with the closure).
            scheme: a 4-joint scheme or any actuated set of 4 to 10 joints.
            settings: weights, bounds and internal-wrench target (default: none).

        Returns:
            The torques, margin and wrenches (:class:`RedundantResult`).
        """
        settings = settings or DistributionSettings()
        actuated = ActuatedSet.of(scheme)
        act = actuated.actuated
        constraint = self.chain.constraint_jacobian(q)
        basis = motion_basis(constraint)
        gamma = pin.rnea(self.model, self.data, q, qd, qdd).copy()
        generalized = self.generalized(qd, gamma, actuated)
        force = basis.T @ generalized
        n_act = basis[act]
        net = object_wrench(self.model, self.data, self.grasped, q, qd, qdd)
        to_multipliers = multiplier_map(constraint)
        left_map = cut_to_left_wrench(constraint, object_rotation6(self.model, self.data), to_multipliers)
        offset, wrench_map = internal_wrench_map(left_map, generalized, net, act)
        bounds = (
            (None, None)
            if settings.peak is None
            else (-np.asarray(settings.peak, float)[act], np.asarray(settings.peak, float)[act])
        )
        sigma = float(singular_values(n_act)[3])
        if sigma < SINGULAR_SIGMA:
            nan6 = np.full(6, np.nan)
            return RedundantResult(
                tau=np.full(10, np.nan),
                status="singular",
                distribution="singular",
                min_sigma=sigma,
                gamma_tree=gamma,
                basis=basis,
                generalized_force=force,
                multipliers=nan6,
                wrenches=HandWrenches(nan6, nan6, nan6, net),
                target_missing=None,
            )
        solution: Distribution = distribute(
            n_act,
            force,
            settings.weights,
            *bounds,
            internal=InternalModel(offset, wrench_map),
            target=settings.internal_target,
            with_sigma=False,  # sigma is the one above
        )
        tau = np.zeros(10)
        tau[act] = solution.tau
        residual = generalized - tau
        left = left_map @ residual
        status = "near_singular" if sigma < self.near_singular_sigma else "ok"
        return RedundantResult(
            tau=tau,
            status=status,
            distribution=str(solution.status[()]),
            min_sigma=sigma,
            gamma_tree=gamma,
            basis=basis,
            generalized_force=force,
            multipliers=to_multipliers @ residual,
            wrenches=decompose(left, net),
            target_missing=None if settings.internal_target is None else solution.missing,
        )

    def inverse_from_actuated(
        self,
        q: np.ndarray,
        qd_act: np.ndarray,
        qdd_act: np.ndarray,
        scheme: Scheme,
        actuated: ActuatedSet,
        settings: DistributionSettings | None = None,
    ) -> tuple[np.ndarray, np.ndarray, RedundantResult]:
        """Complete the rates from a 4-joint scheme's (eq. 9-11), then :meth:`inverse` for ``actuated``.

        For a controller: its 4-DoF feedback law commands the motion through any admissible
        4-joint scheme contained in (or equivalent to) the actuated set.
        Returns (qd, qdd, result); raises ClosureError at that scheme's singularity.
        """
        qd = self.chain.velocities(q, scheme, qd_act)
        qdd = self.chain.accelerations(q, qd, scheme, qdd_act)
        return qd, qdd, self.inverse(q, qd, qdd, actuated, settings)


def is_infeasible(result: RedundantResult) -> bool:
    return result.distribution == INFEASIBLE
