"""The CLIDM of any described pair (model/arm_pair.py), through the motion basis.

Gamma is Pinocchio's RNEA of the tree (both arms, the object's inertia on the first tip, the
model's gravity: the base frame's), in the description's joint order. For m actuated joints A,
every motion that keeps the loop closed is qd = N x (J_c N = 0, N orthonormal, N x m), and the
constraint forces do no work on it, so by virtual work

    N_A^T tau_A = N^T Gamma            (eq. 47 of the paper, written for any N and m)

one m x m solve: tau_A = N_A^-T N^T Gamma. For NAO it is Gamma_act + W^T Gamma_dep
(model/clidm.py): the same torques (tests/dynamics/test_pair_dynamics.py). No 6 x 6 dependent
block is inverted, so a pair whose J_c has rank below 6 is no special case.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from nao_coop_dynamics.model.clidm import NEAR_SINGULAR_SIGMA, DynamicsStatus
from nao_coop_kinematics.analysis.pair_census import ADMISSIBLE_SIGMA
from nao_coop_kinematics.closure.pair_constraint import motion_bases, motion_basis
from nao_coop_kinematics.model.arm_pair import ArmPair


@dataclass(frozen=True)
class PairClidmResult:
    """tau: the motor torques [N m] (N,), zero on the passive joints; gamma: the tree's torques;
    sigma: the smallest singular value of N_A (how far from singular); status."""

    tau: np.ndarray
    gamma: np.ndarray
    sigma: float
    status: DynamicsStatus


class PairDynamics:
    """The CLIDM of ``pair`` (module docstring).

    Args:
        pair: the arms; its model (or ``model``, e.g. ``pair.with_grasp(q)``) with the object.
        model: another model of the same tree (a different grasp), or None.
    """

    def __init__(self, pair: ArmPair, model: pin.Model | None = None):
        self.pair = pair
        self.model = model if model is not None else pair.model
        self.data = self.model.createData()

    def velocity(self, v: np.ndarray) -> np.ndarray:
        """Joint rates (or accelerations) in the description's order as Pinocchio's v."""
        out = np.zeros(self.model.nv)
        out[self.pair.v_index] = v
        return out

    def tree_torques(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        """Gamma, the tree's inverse dynamics [N m], description order."""
        tau = pin.rnea(self.model, self.data, self.pair.to_pinocchio(q), self.velocity(qd), self.velocity(qdd))
        return tau[self.pair.v_index].copy()

    def basis(self, q: np.ndarray, m: int) -> np.ndarray:
        """N (N x m) at ``q``: an orthonormal basis of the joint rates that keep the loop closed.

        Raises:
            ValueError: J_c's rank at ``q`` is not N - m (a special configuration).
        """
        basis = motion_basis(self.pair, self.data, q, m)
        if basis is None:
            raise ValueError(f"J_c's rank here is not {self.pair.n - m}: a special configuration")
        return basis

    def bases(self, qs, m: int) -> np.ndarray:
        """N at each configuration of ``qs``, (T, N, m) (:meth:`basis`'s, batched).

        Raises:
            ValueError: J_c's rank is not N - m at one of them (a special configuration).
        """
        bases = motion_bases(self.pair, self.data, qs, m)
        if bases is None:
            raise ValueError(f"J_c's rank is not {self.pair.n - m} at every sample: a special configuration")
        return bases

    def inverse(
        self,
        q: np.ndarray,
        qd: np.ndarray,
        qdd: np.ndarray,
        actuated: tuple[int, ...],
        m: int | None = None,
        extra: np.ndarray | None = None,
    ) -> PairClidmResult:
        """The motor torques of ``actuated`` (description order) for the closed motion
        (q, qd, qdd) [rad, rad/s, rad/s^2].

        Args:
            actuated: the motors: a scheme of m joints, or a redundant set of k > m.
            m: the mobility (None: len(actuated), a scheme).
            extra: generalized forces the motors must also overcome, added to Gamma (description
                order), e.g. every joint's friction: a passive joint's reaches the motors through N.

        Returns:
            The torques; NaN and SINGULAR where N_A has rank below m (no finite torque). A
            redundant set's are the least-power ones, min tau_A^T tau_A with N_A^T tau_A = N^T Gamma
            (the controller's default distribution, no internal-wrench target): N_A's pseudo-inverse.
        """
        gamma = self.tree_torques(q, qd, qdd)
        if extra is not None:
            gamma = gamma + extra
        m = len(actuated) if m is None else m
        basis = self.basis(q, m)
        rows = basis[list(actuated)]
        sigma = float(np.linalg.svd(rows, compute_uv=False)[m - 1])
        tau = np.zeros(self.pair.n)
        if sigma <= ADMISSIBLE_SIGMA:
            tau[list(actuated)] = np.nan
            return PairClidmResult(tau, gamma, sigma, DynamicsStatus.SINGULAR)
        if len(actuated) == m:
            tau[list(actuated)] = np.linalg.solve(rows.T, basis.T @ gamma)
        else:  # the minimum-norm solution of the m x k system
            tau[list(actuated)] = np.linalg.lstsq(rows.T, basis.T @ gamma, rcond=None)[0]
        status = DynamicsStatus.NEAR_SINGULAR if sigma < NEAR_SINGULAR_SIGMA else DynamicsStatus.OK
        return PairClidmResult(tau, gamma, sigma, status)
