"""Computed-torque control of the closed chain (the controller node's law). Pure.

tau_act = CLIDM at the measured state with the commanded actuated acceleration
qdd_cmd = qdd_ref + Kd (qd_ref - qd) + Kp (q_ref - q) on the actuated joints, the dependent
accelerations following by closure at the measured state; clamped at the peak torque.
``gamma_extra`` (the joints' friction fed forward, control/tracking_terms.py) is added to the
tree's torques before the projection; an integral enters through ``qdd_ref`` (the caller's).
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from nao_coop_dynamics.model.clidm import ClosedLoopDynamics, DynamicsStatus
from nao_coop_kinematics.closure.closure import ClosureError
from nao_coop_kinematics.schemes import Scheme


@dataclass(frozen=True)
class ControlOutput:
    tau: np.ndarray  # (10,) MDH sign convention, zero on passive joints
    saturated: np.ndarray  # (10,) bool
    tracking_error: float  # |q_ref - q| over the actuated joints, rad
    status: DynamicsStatus


def computed_torque(
    dynamics: ClosedLoopDynamics,
    scheme: Scheme,
    q: np.ndarray,
    qd: np.ndarray,
    q_ref: np.ndarray,
    qd_ref: np.ndarray,
    qdd_ref: np.ndarray,
    kp: float,
    kd: float,
    peak: np.ndarray,
    gamma_extra: np.ndarray | None = None,
) -> ControlOutput:
    act = scheme.actuated
    error = q_ref[act] - q[act]
    qdd_cmd = qdd_ref[act] + kd * (qd_ref[act] - qd[act]) + kp * error
    tracking = float(np.linalg.norm(error))
    try:
        # measured dependent rates are replaced by those the closure implies (consistent state)
        qd_closed = dynamics.chain.velocities(q, scheme, qd[act])
        qdd = dynamics.chain.accelerations(q, qd_closed, scheme, qdd_cmd)
    except ClosureError:
        return ControlOutput(
            tau=np.zeros(10), saturated=np.zeros(10, bool), tracking_error=tracking, status=DynamicsStatus.SINGULAR
        )
    result = dynamics.inverse(q, qd_closed, qdd, scheme, gamma_extra)
    if result.status == "singular":
        return ControlOutput(
            tau=np.zeros(10), saturated=np.zeros(10, bool), tracking_error=tracking, status=DynamicsStatus.SINGULAR
        )
    tau = np.clip(result.tau, -peak, peak)
    return ControlOutput(tau=tau, saturated=np.abs(result.tau) > peak, tracking_error=tracking, status=result.status)


def reference_sample(times: Sequence[float], samples: Sequence, t: float, tolerance: float):
    """The reference (q, qd, qdd) for time t from samples at increasing ``times``: the sample
    itself when t falls on one (lock-step: exact); between the two around t, linearly (in real
    time the driver's stamps and the kinematics node's grid differ by a phase); the last one
    when t is past it by at most ``tolerance``; None when there is none (the stream stopped).
    A sample is (q, qd, qdd), or the three stacked in a (3, n) array (the controller's: one
    interpolation for all three, the same numbers); an interpolated one is a (3, n) array."""
    k = bisect.bisect_right(times, t + 1e-9) - 1
    if k < 0:
        return None
    if t - times[k] <= 1e-9:
        return samples[k]
    if k + 1 < len(times):
        w = (t - times[k]) / (times[k + 1] - times[k])
        return (1.0 - w) * np.asarray(samples[k]) + w * np.asarray(samples[k + 1])
    return samples[k] if t - times[k] <= tolerance else None
