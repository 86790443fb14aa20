"""Torque distribution over k >= m motors: N_A^T tau_A = N^T Gamma, and what to do with the rest.

The actuated torques must deliver the generalized force on the m admissible motions,
``N_A^T tau_A = b`` (b = N^T Gamma, :mod:`redundant`; NAO's m is 4, a described pair's its
mobility). With k > m motors the solutions form a (k - m)-dimensional affine set; its
directions load the object without moving it (internal loading). This module chooses one,
sample by sample, lexicographically:

1. if an internal-wrench target is given, the internal wrench closest to it (least squares,
   moments divided by ``length_scale``, NAO's ``LENGTH_SCALE`` by default, so that forces and
   moments weigh alike);
2. among those, the least power loss: least tau^T diag(weights) tau (eq. 48 is unweighted:
   weights 1);
3. within the motors' torque bounds, when given.

Without active bounds the answer is closed form (weighted least norm plus a least-squares
step in the internal directions, all batched over samples). Where that answer exceeds a
bound, the same two stages are solved as small QPs in the k torques (the equality
N_A^T tau = b, the bounds as a box) by ProxQP (``proxsuite``, the dense backend; the
second stage also holds the internal wrench the first reached; when that leaves a single point,
the usual case for k - m <= 6, the first stage's answer is it). The box form matters: the
same problem written in the k - m internal coordinates with general inequalities made
ProxQP 0.8 report non-optimal points as solved. A sample that no torque within the bounds can
serve is ``infeasible``: its torques are the unbounded answer, reported as such.

Change of variables: u = sqrt(w) tau, B = N_A / sqrt(w); B^T u = b. With B = U S V^T
(full SVD), the least-norm u_p = U_m S^-1 V^T b and the internal directions are
Z = U[:, m:]; u = u_p + Z z with ||u||^2 = ||u_p||^2 + ||z||^2, so the least power among
the target's minimizers is the least-norm z, and every z reproduces b exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from proxsuite import proxqp

from nao_coop_kinematics.model.units import LENGTH_SCALE

# statuses, per sample
FREE = "ok"  # the closed form; within the bounds (or no bounds)
BOUNDED = "bounded"  # a bound is active: solved by ProxQP
INFEASIBLE = "infeasible"  # no torques within the bounds; the unbounded answer is reported
SKIPPED = "skipped"  # outside the bounds, not solved: an earlier sample was infeasible (stop_at_infeasible)

QP_EPS = 1e-10
QP_MAX_ITER = 300
QP_EPS_INFEASIBLE = 1e-14
BOUND_TOL = 1e-7  # relative slack when checking a torque against its bound
FEASIBILITY_TOL = 1e-6  # relative residual of N_A^T tau = b at which the box admits a solution


def wrench_scale(length_scale: float) -> np.ndarray:
    """Forces as they are, moments over the characteristic length: the internal wrench's weights."""
    return np.array([1.0, 1.0, 1.0, 1.0 / length_scale, 1.0 / length_scale, 1.0 / length_scale])


WRENCH_SCALE = wrench_scale(LENGTH_SCALE)  # NAO's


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

    tau: (..., k) actuated torques; tau_free: the same without bounds; status: (...,) strings
    (FREE, BOUNDED, INFEASIBLE, SKIPPED);
    sigma: (...,) smallest singular value of N_A / sqrt(w) (0: the motors cannot serve the
    motion); internal: (..., 6) the internal wrench reached (NaN without an InternalModel);
    missing: (..., 6) target minus reached (NaN without a target).
    """

    tau: np.ndarray
    tau_free: np.ndarray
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


def _run_qp(hessian, gradient, eq_matrix, eq_rhs, lower, upper, infeasibility_tolerance):
    n_eq = 0 if eq_matrix is None else eq_matrix.shape[0]
    qp = proxqp.dense.QP(hessian.shape[0], n_eq, 0, True)
    qp.settings.eps_abs = QP_EPS
    qp.settings.eps_primal_inf = infeasibility_tolerance
    qp.settings.eps_dual_inf = infeasibility_tolerance
    qp.settings.max_iter = QP_MAX_ITER
    qp.init(hessian, gradient, eq_matrix, eq_rhs, None, None, None, lower, upper)
    qp.solve()
    return qp.results.info.status == proxqp.QPSolverOutput.PROXQP_SOLVED, qp.results.x.copy()


def _feasible(eq_matrix, eq_rhs, lower, upper) -> bool:
    """Whether some x in the box meets eq_matrix x = eq_rhs: the box-constrained least squares
    min ||A x - b||^2 (ProxQP, box constraints only: always feasible, so no infeasibility
    verdict to trust) reaches zero. True when that solve itself fails (unknown)."""
    ok, x = _run_qp(eq_matrix.T @ eq_matrix, -eq_matrix.T @ eq_rhs, None, None, lower, upper, QP_EPS_INFEASIBLE)
    return not ok or np.linalg.norm(eq_matrix @ x - eq_rhs) <= FEASIBILITY_TOL * max(1.0, np.linalg.norm(eq_rhs))


def _solve_qp(hessian, gradient, eq_matrix, eq_rhs, lower, upper):
    """ProxQP's dense solver with box constraints; (solved, x).

    ProxQP 0.8's primal-infeasibility test calls some feasible problems infeasible (narrow
    boxes, badly scaled problems: found by the tests, even at a tolerance of 1e-14). So a
    problem it does not solve is checked for feasibility (:func:`_feasible`) and, when
    feasible, solved again with the test off: only when that run does not converge in
    ``QP_MAX_ITER`` iterations either is the sample infeasible. (The check replaces what was a
    300-iteration run for every infeasible sample: the same verdicts on 3000 random problems,
    1441 of them infeasible, in 40 % of the time.)"""
    ok, x = _run_qp(hessian, gradient, eq_matrix, eq_rhs, lower, upper, QP_EPS_INFEASIBLE)
    if ok or not _feasible(eq_matrix, eq_rhs, lower, upper):
        return ok, x
    return _run_qp(hessian, gradient, eq_matrix, eq_rhs, lower, upper, 0.0)


def checked_problem(
    n_act: np.ndarray,
    force: np.ndarray,
    weights: np.ndarray | None,
    lower: np.ndarray | None,
    upper: np.ndarray | None,
    internal: InternalModel | None,
    target: np.ndarray | None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray | None, np.ndarray | None]:
    """The arguments of :func:`distribute` checked and as float arrays.

    Returns:
        (n_act, force, weights (k,), lower and upper (..., k) or None); raises
        ValueError naming what is inconsistent.
    """
    n_act = np.asarray(n_act, float)
    force = np.asarray(force, float)
    if n_act.ndim < 2 or n_act.shape[-1] < 1:
        raise ValueError(f"N_A must be (..., k >= m, m); got {n_act.shape}")
    k, m = n_act.shape[-2:]
    if k < m or force.shape != n_act.shape[:-2] + (m,):
        raise ValueError(f"N_A must be (..., k >= m, m) and the force (..., m); got {n_act.shape} and {force.shape}")
    w = np.ones(k) if weights is None else np.asarray(weights, float)
    if w.shape != (k,) or not np.all(np.isfinite(w)) or not np.all(w > 0):
        raise ValueError(f"weights must be {k} positive numbers, got {weights!r}")
    if (lower is None) != (upper is None):
        raise ValueError("give both torque bounds or neither")
    if target is not None and internal is None:
        raise ValueError("an internal-wrench target needs the internal wrench model")
    if lower is not None:
        try:
            lower = np.broadcast_to(np.asarray(lower, float), force.shape[:-1] + (k,))
            upper = np.broadcast_to(np.asarray(upper, float), force.shape[:-1] + (k,))
        except ValueError:
            raise ValueError(
                f"torque bounds must be (k,) or (..., k) with k = {k}; got {np.shape(lower)} and {np.shape(upper)}"
            ) from None
        if np.any(lower > upper):
            raise ValueError("a lower torque bound exceeds its upper bound")
    return n_act, force, w, lower, upper


def distribute(
    n_act: np.ndarray,
    force: np.ndarray,
    weights: np.ndarray | None = None,
    lower: np.ndarray | None = None,
    upper: np.ndarray | None = None,
    internal: InternalModel | None = None,
    target: np.ndarray | None = None,
    stop_at_infeasible: bool = False,
    length_scale: float = LENGTH_SCALE,
) -> Distribution:
    """Actuated torques with N_A^T tau = force, batched over leading dimensions.

    Args:
        n_act: N_A, (..., k, m), k >= m: the actuated rows of a basis of the m admissible motions.
        force: b = N^T Gamma, (..., m), in the same basis.
        weights: (k,) positive; power loss tau^T diag(weights) tau (default ones: eq. 48).
        lower, upper: (k,) or (..., k) torque bounds (both or neither), e.g. -peak and peak.
        internal: the internal wrench as a function of tau (needed for a target, and to
            report the internal wrench reached).
        target: (6,) or (..., 6), the internal wrench wanted, object frame, [force; moment].
        stop_at_infeasible: after the first infeasible sample of a path (the last leading
            axis is the path's samples: each row of a (paths, samples) batch is one), leave the
            path's later samples outside the bounds unsolved (SKIPPED): for a study that only
            needs to know whether a whole path can be served.
        length_scale: [m] the moments' weight in the internal wrench's least squares (NAO's by
            default; a described pair's ``length_scale``).

    Returns:
        The distribution; raises ValueError on inconsistent shapes or bounds.
    """
    n_act, force, w, lower, upper = checked_problem(n_act, force, weights, lower, upper, internal, target)
    scaling = wrench_scale(length_scale)
    k, m = n_act.shape[-2:]
    scale = 1.0 / np.sqrt(w)
    b_mat = n_act * scale[:, None]
    u_full, sigma, vt = np.linalg.svd(b_mat, full_matrices=True)
    sigma_min = sigma[..., m - 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        coeff = np.einsum("...ij,...j->...i", vt, force) / sigma
    u_p = np.einsum("...ij,...j->...i", u_full[..., :, :m], coeff)
    basis = u_full[..., :, m:]  # (..., k, k - m): the internal directions in u
    n_internal = k - m
    shape = force.shape[:-1]
    z = np.zeros(shape + (n_internal,))
    tau_p = u_p * scale
    if internal is not None:
        # internal wrench, scaled: D (offset - E diag(s) (u_p + Z z)) = reached_p - F z
        e_scaled = scaling[:, None] * internal.map * scale  # (..., 6, k)
        reached_p = scaling * internal.offset - np.einsum("...ij,...j->...i", e_scaled, u_p)
        f_mat = e_scaled @ basis  # (..., 6, k - m)
        if target is not None:
            residual = reached_p - scaling * np.asarray(target, float)
            if n_internal:
                z = np.einsum("...ij,...j->...i", np.linalg.pinv(f_mat), residual)
    tau = tau_p + scale * np.einsum("...ij,...j->...i", basis, z)
    tau_free = tau.copy()
    status = np.full(shape, FREE, dtype=object)
    if lower is not None:
        outside = ~_within(tau, lower, upper)
        stopped: set[tuple] = set()  # paths (indices but the last) past an infeasible sample
        for index in zip(*np.nonzero(outside)) if shape else ([()] if outside else []):
            index = tuple(int(i) for i in index)
            path = index[:-1]
            lower_i, upper_i = lower[index], upper[index]
            if path in stopped:
                status[index] = SKIPPED
                continue
            if n_internal == 0:
                status[index] = INFEASIBLE
                if stop_at_infeasible:
                    stopped.add(path)
                continue
            # in tau: least tau^T diag(w) tau, N_A^T tau = b, lower <= tau <= upper
            eq_matrix, eq_rhs = n_act[index].T, force[index]
            ok = True
            if target is not None:
                t_i = np.asarray(target, float)[index if np.ndim(target) > 1 else ()]
                e_i = scaling[:, None] * internal.map[index]
                miss = scaling * (internal.offset[index] - t_i)  # scaled miss = miss - e_i tau
                ok, tau_1 = _solve_qp(e_i.T @ e_i, -e_i.T @ miss, eq_matrix, eq_rhs, lower_i, upper_i)
                if ok:
                    # keep the internal wrench reached (its part the internal directions move)
                    _, s_f, vt_f = np.linalg.svd(f_mat[index], full_matrices=False)
                    rows = vt_f[s_f > 1e-10 * max(1.0, s_f.max(initial=0.0))] @ basis[index].T / scale
                    if rows.size:
                        eq_matrix, eq_rhs = np.vstack([eq_matrix, rows]), np.concatenate([eq_rhs, rows @ tau_1])
            if ok and eq_matrix.shape[0] == k:  # the equalities leave one point: the first stage's
                candidate = tau_1
            elif ok:
                ok, candidate = _solve_qp(np.diag(w), np.zeros(k), eq_matrix, eq_rhs, lower_i, upper_i)
            if ok and _within(candidate, lower_i, upper_i):
                tau[index], status[index] = candidate, BOUNDED
            else:
                status[index] = INFEASIBLE
                if stop_at_infeasible:
                    stopped.add(path)
    if internal is not None:
        reached = internal.offset - np.einsum("...ij,...j->...i", internal.map, tau)
    else:
        reached = np.full(shape + (6,), np.nan)
    missing = (np.asarray(target, float) - reached) if target is not None else np.full(shape + (6,), np.nan)
    return Distribution(tau=tau, tau_free=tau_free, status=status, sigma=sigma_min, internal=reached, missing=missing)
