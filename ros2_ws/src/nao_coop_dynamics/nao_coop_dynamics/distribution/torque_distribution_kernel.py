"""The torque distribution over k >= 4 motors, compiled: :func:`torque_distribution.distribute`
in C++ (``src/torque_distribution.cpp``, ProxQP through proxsuite's C++ API).

Same arguments, same answer, same :class:`~torque_distribution.Distribution`: the Python
module is the readable reference it is tested against (tests/dynamics/
test_torque_distribution_kernel.py), this one is what the study and the controller call. The
reference batches with numpy and calls ProxQP from Python once per bound-binding sample; here
one call serves a whole path.
"""

from __future__ import annotations

import nao_coop_native
import numpy as np

from nao_coop_dynamics.distribution.torque_distribution import (
    BOUND_TOL,
    BOUNDED,
    FEASIBILITY_TOL,
    FREE,
    INFEASIBLE,
    QP_EPS,
    QP_EPS_INFEASIBLE,
    QP_MAX_ITER,
    SKIPPED,
    WRENCH_SCALE,
    Distribution,
    InternalModel,
    checked_problem,
)
from nao_coop_kinematics.closure.closure_kernel import status_table

# native status codes (nao_coop_native.DistributionStatus) -> the reference's names
STATUS_NAMES = np.array(
    status_table(
        nao_coop_native.DistributionStatus,
        {"FREE": FREE, "BOUNDED": BOUNDED, "INFEASIBLE": INFEASIBLE, "SKIPPED": SKIPPED},
    ),
    dtype=object,
)


def distribute(
    n_act: np.ndarray,
    force: np.ndarray,
    weights: np.ndarray | None = None,
    lower: np.ndarray | None = None,
    upper: np.ndarray | None = None,
    internal: InternalModel | None = None,
    target: np.ndarray | None = None,
    stop_at_infeasible: bool = False,
    with_sigma: bool = True,
) -> Distribution:
    """Actuated torques with N_A^T tau = force, batched over leading dimensions.

    Args:
        n_act: N_A, (..., k, 4), 4 <= k <= 10.
        force: b = N^T Gamma, (..., 4).
        weights, lower, upper, internal, target, stop_at_infeasible: as
            :func:`torque_distribution.distribute`.
        with_sigma: compute ``sigma`` (False: NaN; the SVD it needs is two thirds of a free
            sample's cost, and the study does not use it).

    Returns:
        The distribution; raises ValueError on inconsistent shapes or bounds.
    """
    n_act, force, w, lower, upper = checked_problem(n_act, force, weights, lower, upper, internal, target)
    k = n_act.shape[-2]
    shape = force.shape[:-1]
    count = int(np.prod(shape, dtype=int))
    offset = wrench_map = None
    if internal is not None:
        offset = np.broadcast_to(np.asarray(internal.offset, float), shape + (6,)).reshape(count, 6)
        wrench_map = np.broadcast_to(np.asarray(internal.map, float), shape + (6, k)).reshape(count, 6 * k)
    return _native_distribute(
        n_act.reshape(count, 4 * k),
        force,
        w,
        lower,
        upper,
        offset,
        wrench_map,
        target,
        stop_at_infeasible,
        max(shape[-1], 1) if shape else 1,  # samples per path
        with_sigma,
        shape,
    )


def _native_distribute(
    n_act_rows,
    force,
    w,
    lower,
    upper,
    offset_rows,
    map_rows,
    target,
    stop_at_infeasible,
    path_samples,
    with_sigma,
    shape,
    **gather,
) -> Distribution:
    """nao_coop_native.distribute on rows (one per sample of the batch ``shape``), with the reference's
    tolerances; its answer reshaped to ``shape``. ``gather``: distribute_on_paths's arrays."""
    count, k = int(np.prod(shape, dtype=int)), len(w)
    target_rows = None if target is None else np.broadcast_to(np.asarray(target, float), shape + (6,)).reshape(count, 6)
    if lower is not None:  # (..., k) already (checked_problem)
        lower, upper = lower.reshape(count, k), upper.reshape(count, k)
    out = nao_coop_native.distribute(
        n_act_rows,
        force.reshape(count, 4),
        w,
        lower,
        upper,
        offset_rows,
        map_rows,
        target_rows,
        stop_at_infeasible,
        path_samples,
        with_sigma,
        WRENCH_SCALE,
        QP_EPS,
        QP_EPS_INFEASIBLE,
        QP_MAX_ITER,
        BOUND_TOL,
        FEASIBILITY_TOL,
        **gather,
    )
    return Distribution(
        tau=out.tau.reshape(shape + (k,)),
        tau_free=out.tau_free.reshape(shape + (k,)),
        status=STATUS_NAMES[out.status].reshape(shape),
        sigma=out.sigma.reshape(shape),
        internal=out.internal.reshape(shape + (6,)),
        missing=out.missing.reshape(shape + (6,)),
    )


def distribute_on_paths(
    paths_basis: np.ndarray,
    joints: np.ndarray,
    path_of: np.ndarray,
    force: np.ndarray,
    weights: np.ndarray | None = None,
    lower: np.ndarray | None = None,
    upper: np.ndarray | None = None,
    offset: np.ndarray | None = None,
    paths_map: np.ndarray | None = None,
    target: np.ndarray | None = None,
    stop_at_infeasible: bool = False,
    with_sigma: bool = True,
) -> Distribution:
    """:func:`distribute` for P (path, set) pairs whose N_A and internal-wrench map are rows and
    columns of per-path arrays of all 10 joints: pair p is path ``path_of[p]`` with the joints
    ``joints[p]``. The same answer as :func:`distribute` on the gathered arrays, without
    gathering them (sets sharing a path share its arrays: the study's batches).

    Args:
        paths_basis: (L, n, 10, 4) N = [I; W] of L paths of n samples.
        joints: (P, k) each pair's actuated joints (0-9).
        path_of: (P,) each pair's path.
        force: (P, n, 4) b of each pair.
        weights, lower, upper, target, stop_at_infeasible, with_sigma: as :func:`distribute`
            (bounds (k,), (P, 1, k) or (P, n, k); ``stop_at_infeasible`` per pair).
        offset: (P, n, 6) the internal wrench's offset of each pair, with ``paths_map``
            (L, n, 6, 10), the map of all 10 joints: w = offset - map[:, joints] tau.

    Returns:
        The distribution, (P, n, ...); raises ValueError on inconsistent shapes or indices.
    """
    paths_basis = np.ascontiguousarray(paths_basis, float)
    joints = np.asarray(joints)
    path_of = np.asarray(path_of)
    if paths_basis.ndim != 4 or paths_basis.shape[2:] != (10, 4):
        raise ValueError(f"paths_basis must be (paths, samples, 10, 4); got {paths_basis.shape}")
    paths, n = paths_basis.shape[:2]
    if joints.ndim != 2 or path_of.shape != joints.shape[:1] or not 4 <= joints.shape[1] <= 10:
        raise ValueError(f"joints must be (pairs, 4..10) and path_of (pairs,); got {joints.shape} and {path_of.shape}")
    if joints.size and (joints.min() < 0 or joints.max() > 9 or path_of.min() < 0 or path_of.max() >= paths):
        raise ValueError("a joint index outside 0-9 or a path index outside the paths given")
    pairs, k = joints.shape
    if (offset is None) != (paths_map is None):
        raise ValueError("give the internal wrench's offset and paths_map together")
    if offset is not None and (np.shape(offset) != (pairs, n, 6) or np.shape(paths_map) != (paths, n, 6, 10)):
        raise ValueError(f"offset must be ({pairs}, {n}, 6) and paths_map ({paths}, {n}, 6, 10)")
    # the checks of the gathered problem, on a stand-in N_A of the right shape (never read)
    stand_in = np.broadcast_to(np.zeros(1), (pairs, n, k, 4))
    internal = (
        None if offset is None else InternalModel(offset=offset, map=np.broadcast_to(np.zeros(1), (pairs, n, 6, k)))
    )
    _, force, w, lower, upper = checked_problem(stand_in, force, weights, lower, upper, internal, target)
    count = pairs * n
    return _native_distribute(
        np.empty((0, 4 * k)),
        force,
        w,
        lower,
        upper,
        None if offset is None else np.asarray(offset, float).reshape(count, 6),
        None,
        target,
        stop_at_infeasible,
        n,
        with_sigma,
        (pairs, n),
        paths_basis=paths_basis.reshape(paths * n, 40),
        paths_map=None if paths_map is None else np.ascontiguousarray(paths_map, float).reshape(paths * n, 60),
        joints=joints.astype(int).ravel().tolist(),
        path_of=path_of.astype(int).tolist(),
    )
