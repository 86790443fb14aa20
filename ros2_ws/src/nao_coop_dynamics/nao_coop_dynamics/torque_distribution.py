"""Torque distribution over k >= 4 motors: N_A^T tau_A = N^T Gamma, and what to do with the rest.

The actuated torques must deliver the generalized force on the 4 admissible motions,
``N_A^T tau_A = b`` (b = N^T Gamma, :mod:`redundant`). With k > 4 motors the solutions form
a (k - 4)-dimensional affine set; its directions load the object without moving it
(internal loading). This module chooses one, sample by sample, lexicographically:

1. if an internal-wrench target is given, the internal wrench closest to it (least squares,
   moments divided by ``LENGTH_SCALE`` so that forces and moments weigh alike);
2. among those, the least power loss: least tau^T diag(weights) tau (eq. 48 is unweighted:
   weights 1);
3. within the motors' torque bounds, when given.

Without active bounds the answer is closed form (weighted least norm plus a least-squares
step in the internal directions, all batched over samples). Where that answer exceeds a
bound, the same two stages are solved as small QPs in the k - 4 internal coordinates by
ProxQP (``proxsuite``, the dense backend). A sample that no torque within the bounds can
serve is ``infeasible``: its torques are the unbounded answer, reported as such.

Change of variables: u = sqrt(w) tau, B = N_A / sqrt(w); B^T u = b. With B = U S V^T
(full SVD), the least-norm u_p = U_4 S^-1 V^T b and the internal directions are
Z = U[:, 4:]; u = u_p + Z z with ||u||^2 = ||u_p||^2 + ||z||^2, so the least power among
the target's minimizers is the least-norm z, and every z reproduces b exactly.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from proxsuite import proxqp

from nao_coop_kinematics.actuation import DOF
from nao_coop_kinematics.screws import LENGTH_SCALE

# statuses, per sample
FREE = "ok"  # the closed form; within the bounds (or no bounds)
BOUNDED = "bounded"  # a bound is active: solved by ProxQP
INFEASIBLE = "infeasible"  # no torques within the bounds; the unbounded answer is reported

QP_EPS = 1e-10
QP_MAX_ITER = 300
BOUND_TOL = 1e-7  # relative slack when checking a torque against its bound
WRENCH_SCALE = np.array([1.0, 1.0, 1.0, 1.0 / LENGTH_SCALE, 1.0 / LENGTH_SCALE, 1.0 / LENGTH_SCALE])


@dataclass(frozen=True)
class InternalModel:
    """The internal wrench as an affine function of the actuated torques: w = offset - map tau_A.

    offset: (..., 6); map: (..., 6, k) (see :func:`internal_wrench.internal_wrench_map`).
    """

    offset: np.ndarray
    map: np.ndarray


@dataclass(frozen=True)
class Distribution:
    """Batched result (leading dimensions as the inputs').

    tau: (..., k) actuated torques; status: (...,) strings (FREE, BOUNDED, INFEASIBLE);
    sigma: (...,) smallest singular value of N_A / sqrt(w) (0: the motors cannot serve the
    motion); internal: (..., 6) the internal wrench reached (NaN without an InternalModel);
    missing: (..., 6) target minus reached (NaN without a target).
    """

    tau: np.ndarray
    status: np.ndarray
    sigma: np.ndarray
    internal: np.ndarray
    missing: np.ndarray

    @property
    def infeasible(self) -> np.ndarray:
        return self.status == INFEASIBLE


def _within(tau: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    slack = BOUND_TOL * np.maximum(1.0, np.maximum(np.abs(lower), np.abs(upper)))
    return np.all((tau >= lower - slack) & (tau <= upper + slack), axis=-1)


def _solve_qp(hessian, gradient, eq_matrix, eq_rhs, ineq, low, high):
    result = proxqp.dense.solve(hessian, gradient, eq_matrix, eq_rhs, ineq, low, high, eps_abs=QP_EPS,
                                max_iter=QP_MAX_ITER)
    return result.info.status == proxqp.QPSolverOutput.PROXQP_SOLVED, result.x


def distribute(n_act: np.ndarray, force: np.ndarray, weights: np.ndarray | None = None,
               lower: np.ndarray | None = None, upper: np.ndarray | None = None,
               internal: InternalModel | None = None, target: np.ndarray | None = None) -> Distribution:
    """Actuated torques with N_A^T tau = force, batched over leading dimensions.

    Args:
        n_act: N_A, (..., k, 4), k >= 4: the actuated rows of a basis of the admissible motions.
        force: b = N^T Gamma, (..., 4), in the same basis.
        weights: (k,) positive; power loss tau^T diag(weights) tau (default ones: eq. 48).
        lower, upper: (k,) torque bounds (both or neither), e.g. -peak and peak.
        internal: the internal wrench as a function of tau (needed for a target, and to
            report the internal wrench reached).
        target: (6,) or (..., 6), the internal wrench wanted, object frame, [force; moment].

    Returns:
        The distribution; raises ValueError on inconsistent shapes or bounds.
    """
    n_act = np.asarray(n_act, float)
    force = np.asarray(force, float)
    k = n_act.shape[-2]
    if n_act.shape[-1] != DOF or k < DOF or force.shape != n_act.shape[:-2] + (DOF,):
        raise ValueError(f"N_A must be (..., k >= 4, 4) and the force (..., 4); got {n_act.shape} and {force.shape}")
    w = np.ones(k) if weights is None else np.asarray(weights, float)
    if w.shape != (k,) or not np.all(np.isfinite(w)) or not np.all(w > 0):
        raise ValueError(f"weights must be {k} positive numbers, got {weights!r}")
    if (lower is None) != (upper is None):
        raise ValueError("give both torque bounds or neither")
    if target is not None and internal is None:
        raise ValueError("an internal-wrench target needs the internal wrench model")
    scale = 1.0 / np.sqrt(w)
    b_mat = n_act * scale[:, None]
    u_full, sigma, vt = np.linalg.svd(b_mat, full_matrices=True)
    sigma_min = sigma[..., DOF - 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        coeff = np.einsum("...ij,...j->...i", vt, force) / sigma
    u_p = np.einsum("...ij,...j->...i", u_full[..., :, :DOF], coeff)
    basis = u_full[..., :, DOF:]  # (..., k, m): internal directions in u
    m = k - DOF
    shape = force.shape[:-1]
    z = np.zeros(shape + (m,))
    tau_p = u_p * scale
    if internal is not None:
        # internal wrench, scaled: D (offset - E diag(s) (u_p + Z z)) = reached_p - F z
        e_scaled = WRENCH_SCALE[:, None] * internal.map * scale  # (..., 6, k)
        reached_p = WRENCH_SCALE * internal.offset - np.einsum("...ij,...j->...i", e_scaled, u_p)
        f_mat = e_scaled @ basis  # (..., 6, m)
        if target is not None:
            residual = reached_p - WRENCH_SCALE * np.asarray(target, float)
            if m:
                z = np.einsum("...ij,...j->...i", np.linalg.pinv(f_mat), residual)
    tau = tau_p + scale * np.einsum("...ij,...j->...i", basis, z)
    status = np.full(shape, FREE, dtype=object)
    if lower is not None:
        lower = np.broadcast_to(np.asarray(lower, float), (k,))
        upper = np.broadcast_to(np.asarray(upper, float), (k,))
        if np.any(lower > upper):
            raise ValueError("a lower torque bound exceeds its upper bound")
        outside = ~_within(tau, lower, upper)
        for index in zip(*np.nonzero(outside)) if shape else ([()] if outside else []):
            index = tuple(index)
            if m == 0:
                status[index] = INFEASIBLE
                continue
            ineq = scale[:, None] * basis[index]  # tau = tau_p + ineq z
            low, high = lower - tau_p[index], upper - tau_p[index]
            if target is not None:
                f_i, r_i = f_mat[index], reached_p[index] - WRENCH_SCALE * np.asarray(target, float)[
                    index if np.ndim(target) > 1 else ()]
                ok, z1 = _solve_qp(f_i.T @ f_i, -f_i.T @ r_i, None, None, ineq, low, high)
                if ok:
                    # keep the reached wrench; least power among those: rows of range(F^T)
                    _, s_f, vt_f = np.linalg.svd(f_i, full_matrices=False)
                    rows = vt_f[s_f > 1e-10 * max(1.0, s_f.max(initial=0.0))]
                    ok, z_i = _solve_qp(np.eye(m), np.zeros(m), rows if rows.size else None,
                                        rows @ z1 if rows.size else None, ineq, low, high)
            else:
                ok, z_i = _solve_qp(np.eye(m), np.zeros(m), None, None, ineq, low, high)
            candidate = tau_p[index] + ineq @ z_i if ok else None
            if ok and _within(candidate, lower, upper):
                tau[index], z[index], status[index] = candidate, z_i, BOUNDED
            else:
                status[index] = INFEASIBLE
    if internal is not None:
        reached = internal.offset - np.einsum("...ij,...j->...i", internal.map, tau)
    else:
        reached = np.full(shape + (6,), np.nan)
    missing = (np.asarray(target, float) - reached) if target is not None else np.full(shape + (6,), np.nan)
    return Distribution(tau=tau, status=status, sigma=sigma_min, internal=reached, missing=missing)
