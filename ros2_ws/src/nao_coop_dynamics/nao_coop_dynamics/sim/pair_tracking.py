"""A described pair tracking a closed reference path on a plant, in one process: the loop the
node suite runs (the driver's step, the controller's cycle), without ROS. Pure.

Each control period the law (control/pair_computed_torque.py) takes the measured state and the
reference sample at that time, the plant integrates the period under the torques (zero-order
hold), and the actuated joints' error is read against the reference at the period's end.
The reference: e.g. a study path within the peak torques (study/pair_study.motion_within_peaks).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from nao_coop_dynamics.control.pair_computed_torque import PairComputedTorque


@dataclass(frozen=True)
class Tracking:
    """The actuated joints' tracking error [rad] (rms over joints and samples, and the largest),
    the plant's largest closure residual [m, rad] and the periods a torque was clamped."""

    rms: float
    max: float
    residual: float
    saturated: int
    periods: int


def track(plant, law: PairComputedTorque, actuated: tuple[int, ...], t, q, qd, qdd) -> Tracking:
    """Run ``law`` on ``plant`` along the reference (t, q, qd, qdd: a closed path, (samples, N)).

    Args:
        plant: a pair plant (sim/mujoco/pair_plant.py): set_state, step, q, qd.
        law: the controller.
        actuated: the scheme (or redundant set) the motors drive.
        t, q, qd, qdd: the reference's samples (two at least); its period is the control period.

    Raises:
        ValueError: fewer than two samples.
    """
    if len(t) < 2:
        raise ValueError(f"a reference of {len(t)} samples: tracking needs two at least")
    plant.set_scheme(actuated)
    plant.set_state(q[0], qd[0])
    errors, residual, saturated = [], 0.0, 0
    a = list(actuated)
    for k in range(len(t) - 1):
        since = float(t[k] - t[k - 1]) if k else 0.0  # the integral's growth: the period just run
        command = law.command(actuated, plant.q, plant.qd, q[k], qd[k], qdd[k], since)
        step = plant.step(command.tau, float(t[k + 1] - t[k]))
        errors.append(step.q[a] - q[k + 1][a])
        residual = max(residual, step.residual)
        saturated += command.saturated
    errors = np.array(errors)
    return Tracking(
        rms=float(np.sqrt(np.mean(errors**2))),
        max=float(np.abs(errors).max()),
        residual=float(residual),
        saturated=int(saturated),
        periods=len(errors),
    )
