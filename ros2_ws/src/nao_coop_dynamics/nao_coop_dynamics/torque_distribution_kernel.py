"""The torque distribution over k >= 4 motors, compiled: :func:`torque_distribution.distribute`
in C++ (``src/torque_distribution.cpp``, ProxQP through proxsuite's C++ API).

Same arguments, same answer, same :class:`~torque_distribution.Distribution`: the Python
module is the readable reference it is tested against (tests/dynamics/
test_torque_distribution_kernel.py), this one is what the study and the controller call. The
reference batches with numpy and calls ProxQP from Python once per bound-binding sample; here
one call serves a whole path.
"""

from __future__ import annotations

import numpy as np

from . import native
from .torque_distribution import (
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

# native status codes (torque_distribution.hpp's DistributionStatus) -> the reference's names
STATUS_NAMES = np.array([FREE, BOUNDED, INFEASIBLE, SKIPPED], dtype=object)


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
    offset = wrench_map = target_rows = None
    if internal is not None:
        offset = np.broadcast_to(np.asarray(internal.offset, float), shape + (6,)).reshape(count, 6)
        wrench_map = np.broadcast_to(np.asarray(internal.map, float), shape + (6, k)).reshape(count, 6 * k)
    if target is not None:
        target_rows = np.broadcast_to(np.asarray(target, float), shape + (6,)).reshape(count, 6)
    if lower is not None:  # (..., k) already (checked_problem)
        lower, upper = lower.reshape(count, k), upper.reshape(count, k)
    tau, tau_free, status, sigma, reached, missing = native.distribute(
        n_act.reshape(count, 4 * k),
        force.reshape(count, 4),
        w,
        lower,
        upper,
        offset,
        wrench_map,
        target_rows,
        stop_at_infeasible,
        max(shape[-1], 1) if shape else 1,  # samples per path
        with_sigma,
        WRENCH_SCALE,
        QP_EPS,
        QP_EPS_INFEASIBLE,
        QP_MAX_ITER,
        BOUND_TOL,
        FEASIBILITY_TOL,
    )
    return Distribution(
        tau=tau.reshape(shape + (k,)),
        tau_free=tau_free.reshape(shape + (k,)),
        status=STATUS_NAMES[status].reshape(shape),
        sigma=sigma.reshape(shape),
        internal=reached.reshape(shape + (6,)),
        missing=missing.reshape(shape + (6,)),
    )
