"""Computed-torque control with k >= 4 motors (the controller's law for a redundant scheme). Pure.

The closed chain has 4 degrees of freedom whatever the number of motors, so the feedback
acts on the motion, through the orthonormal basis N (10x4, J_s N = 0) of its admissible
rates, and the k torques come from the distribution of :mod:`torque_distribution`:

1. rates: v = N_A^+ qd_A, qd_c = N v (the admissible rates closest to the measured actuated
   rates in least squares; for k = 4, N_A is square and qd_c is the closure's eq. 9 rates);
2. commanded actuated acceleration, per actuated joint:
   qdd_A,cmd = qdd_ref,A + Kd (qd_ref,A - qd_A) + Kp (q_ref,A - q_A);
3. the chain's acceleration: every admissible one is qdd = qdd_0 + N a, with
   qdd_0 = -J_s^+ Jdot_s qd_c (the least-norm solution of J_s qdd = -Jdot_s qd_c), and
   a = N_A^+ (qdd_A,cmd - qdd_0,A): the commanded motion projected on the 4 degrees of
   freedom (least squares over the k actuated joints, exact for k = 4);
4. torques: N_A^T tau_A = N^T Gamma_tree(q, qd_c, qdd) with the internal-wrench target, the
   weights and the peak torques (:meth:`redundant.RedundantDynamics.inverse`), then clamped
   at the peak torque (which changes nothing unless the distribution was infeasible).

For k = 4 this is :func:`control.computed_torque` (tested to 1e-10); the controller node keeps
the compiled kernel for it and calls this law only for k > 4.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from nao_coop_dynamics.distribution.torque_distribution import BOUND_TOL, BOUNDED, FREE, INFEASIBLE
from nao_coop_dynamics.model.internal_wrench import squeeze_wrench
from nao_coop_dynamics.model.redundant import DistributionSettings, RedundantDynamics
from nao_coop_kinematics.actuation import ActuatedSet, motion_basis
from nao_coop_kinematics.closure.closure import SINGULAR_SIGMA
from nao_coop_kinematics.closure.linalg import solve
from nao_coop_kinematics.schemes import Scheme

# the QP's status as controller/status reports it
QP_NOT_USED = "not_used"  # k = 4: the torques are fixed by the motion, nothing is distributed
QP_UNBOUNDED = "unbounded"  # k > 4, the closed form is within the peak torques: no QP needed
QP_SOLVED = "solved"  # a peak torque is active: ProxQP solved the bounded problem
QP_INFEASIBLE = "infeasible"  # no torques within the peak torques: the unbounded ones, clamped
QP_SINGULAR = "singular"  # rank(N_A) < 4: no torque commanded
QP_STATUS = {FREE: QP_UNBOUNDED, BOUNDED: QP_SOLVED, INFEASIBLE: QP_INFEASIBLE, "singular": QP_SINGULAR}


@dataclass(frozen=True)
class RedundantCycle:
    """One control cycle with k motors.

    tau: (10,) MDH sign convention, zero on passive joints, clamped at the peak torque (zero
    when singular); saturated: (10,) bool, a torque the clamp changed; tracking_error:
    |q_ref - q| over the actuated joints (rad); status: "ok", "near_singular", "singular";
    sigma: smallest singular value of N_A (unit-free); qp_status: see QP_STATUS;
    internal: (6,) the left hand's internal wrench on the object (object frame, [force;
    moment]) of the distribution's torques; target: (6,) the internal wrench asked for (NaN:
    none); missing: target minus reached (NaN without a target); qd, qdd: the chain's rates
    and accelerations the torques are for.
    """

    tau: np.ndarray
    saturated: np.ndarray
    tracking_error: float
    status: str
    sigma: float
    qp_status: str
    internal: np.ndarray
    target: np.ndarray
    missing: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray


def commanded_motion(
    dynamics: RedundantDynamics,
    actuated: list[int],
    q: np.ndarray,
    qd: np.ndarray,
    q_ref: np.ndarray,
    qd_ref: np.ndarray,
    qdd_ref: np.ndarray,
    kp: float,
    kd: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Steps 1-3 of the module's law: the admissible rates and accelerations commanded.

    Args:
        dynamics: the generalized CLIDM (its chain).
        actuated: the k actuated joints.
        q, qd: measured positions and rates (10 each, q closed).
        q_ref, qd_ref, qdd_ref: the reference (10 each).
        kp, kd: the gains.

    Returns:
        (qd_c, qdd, N, sigma): closed rates, admissible accelerations, the basis N and the
        smallest singular value of N_A (the rates are NaN when sigma < SINGULAR_SIGMA).
    """
    constraint = dynamics.chain.constraint_jacobian(q)
    basis = motion_basis(constraint)
    n_act = basis[actuated]
    u, singular, vt = np.linalg.svd(n_act, full_matrices=False)  # one SVD: the margin and N_A^+
    sigma = float(singular[3])
    if sigma < SINGULAR_SIGMA:
        nan = np.full(10, np.nan)
        return nan, nan, basis, sigma
    pinv_act = (vt.T / singular) @ u.T
    qd_c = basis @ (pinv_act @ qd[actuated])
    qdd_cmd = qdd_ref[actuated] + kd * (qd_ref[actuated] - qd[actuated]) + kp * (q_ref[actuated] - q[actuated])
    drift = dynamics.chain.drift(q, qd_c)
    # least norm, J_s^T (J_s J_s^T)^-1: J_s has full row rank away from the arms' own singularities
    qdd_0 = -constraint.T @ solve(constraint @ constraint.T, drift)
    qdd = qdd_0 + basis @ (pinv_act @ (qdd_cmd - qdd_0[actuated]))
    return qd_c, qdd, basis, sigma


def redundant_torque(
    dynamics: RedundantDynamics,
    joint_set: Scheme | ActuatedSet,
    q: np.ndarray,
    qd: np.ndarray,
    q_ref: np.ndarray,
    qd_ref: np.ndarray,
    qdd_ref: np.ndarray,
    kp: float,
    kd: float,
    peak: np.ndarray,
    weights: np.ndarray | None = None,
    internal_target: np.ndarray | None = None,
) -> RedundantCycle:
    """The controller's cycle for any 4 to 10 actuated joints (the module's law).

    Args:
        dynamics: the generalized CLIDM of the controller's model (grasped object included).
        joint_set: the actuated joints (a Scheme or an ActuatedSet).
        q, qd: measured positions and rates (10 each).
        q_ref, qd_ref, qdd_ref: the reference for this time (10 each).
        kp, kd: gains [1/s^2], [1/s].
        peak: (10,) peak torques: the distribution's bounds and the clamp.
        weights: (10,) positive power-loss weights of the joints (the actuated ones are used;
            None: eq. 48, unweighted).
        internal_target: (6,) the internal wrench wanted (object frame; None: least power).

    Returns:
        A RedundantCycle.
    """
    actuated_set = ActuatedSet.of(joint_set)
    act = actuated_set.actuated
    q, qd = np.asarray(q, float), np.asarray(qd, float)
    error = np.asarray(q_ref, float)[act] - q[act]
    tracking = float(np.linalg.norm(error))
    target = np.full(6, np.nan) if internal_target is None else np.asarray(internal_target, float)
    qd_c, qdd, _, sigma = commanded_motion(
        dynamics, act, q, qd, np.asarray(q_ref, float), np.asarray(qd_ref, float), np.asarray(qdd_ref, float), kp, kd
    )
    minimal = actuated_set.k == 4
    if sigma < SINGULAR_SIGMA:
        nan6 = np.full(6, np.nan)
        return RedundantCycle(
            np.zeros(10), np.zeros(10, bool), tracking, "singular", sigma, QP_SINGULAR, nan6, target, nan6, qd_c, qdd
        )
    settings = DistributionSettings(
        weights=None if weights is None else np.asarray(weights, float)[act],
        peak=None if minimal else peak,  # k = 4: nothing to distribute, the clamp alone applies
        internal_target=None if minimal else internal_target,
    )
    result = dynamics.inverse(q, qd_c, qdd, actuated_set, settings)
    if result.status == "singular":
        nan6 = np.full(6, np.nan)
        return RedundantCycle(
            np.zeros(10), np.zeros(10, bool), tracking, "singular", sigma, QP_SINGULAR, nan6, target, nan6, qd_c, qdd
        )
    peak = np.asarray(peak, float)
    tau = np.clip(result.tau, -peak, peak)
    saturated = np.abs(result.tau) > peak * (
        1.0 + (0.0 if minimal else BOUND_TOL)
    )  # a QP's bound is met to a tolerance
    qp_status = QP_NOT_USED if minimal else QP_STATUS[result.distribution]
    # the distribution's internal wrench; where the clamp moved the torques (infeasible) the
    # motion is not the commanded one either, and this is the wrench that was planned
    internal = result.wrenches.internal
    missing = target - internal
    return RedundantCycle(
        tau, saturated, tracking, result.status, sigma, qp_status, internal, target, missing, qd_c, qdd
    )


TARGET_MODES = ("none", "squeeze", "wrench")


def internal_target(model, mode: str, squeeze: float, wrench) -> np.ndarray | None:
    """The internal-wrench target the controller's parameters name.

    Args:
        model: the grasped model (the grasp points, for a squeeze).
        mode: "none" (least power), "squeeze" (``squeeze`` newtons between the grasp points,
            :func:`internal_wrench.squeeze_wrench`) or "wrench" (``wrench`` as given).
        squeeze: N, positive pushes the hands towards each other.
        wrench: 6 values, [force N; moment N m], object frame.

    Returns:
        The target (6,), or None for "none"; ValueError for another mode.
    """
    if mode == "none":
        return None
    if mode == "squeeze":
        return squeeze_wrench(model, squeeze)
    if mode == "wrench":
        return np.asarray(wrench, float).reshape(6)
    raise ValueError(f"internal target mode {mode!r} is not one of {', '.join(TARGET_MODES)}")


def redundant_cycle(
    dynamics: RedundantDynamics,
    joint_set: Scheme | ActuatedSet,
    q: np.ndarray,
    qd: np.ndarray,
    reference: np.ndarray,
    kp: float,
    kd: float,
    peak: np.ndarray,
    setting: Callable[[str], Any],
) -> RedundantCycle:
    """The controller node's cycle for 5 to 10 motors: :func:`redundant_torque` under its live parameters.

    Args:
        dynamics, joint_set, q, qd, kp, kd, peak: as :func:`redundant_torque`'s.
        reference: (3, 10): q_ref, qd_ref, qdd_ref stacked.
        setting: a parameter's current value by name: ``internal_target`` (a mode of
            :func:`internal_target`), ``squeeze``, ``internal_wrench_target``, ``motor_weights``.

    Returns:
        A RedundantCycle.
    """
    target = internal_target(
        dynamics.model, setting("internal_target"), setting("squeeze"), setting("internal_wrench_target")
    )
    weights = np.asarray(setting("motor_weights"), float)
    return redundant_torque(dynamics, joint_set, q, qd, *reference, kp, kd, peak, weights, target)
