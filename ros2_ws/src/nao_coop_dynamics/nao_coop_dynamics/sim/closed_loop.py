"""The controller and a plant in lock-step, in-process, without ROS. Pure.

What the node suite does in lock-step mode, cycle by cycle: the plant's state at t goes to
the controller (:func:`~nao_coop_dynamics.control.control.computed_torque` with the reference at t),
whose torques the plant applies over [t, t + dt]. A scheme switch at time t_s takes effect
in both at the same cycle: the first command computed under the new scheme is the first one
the plant applies with the new scheme's motors live (the switch protocol of the driver).
The demo's reference is planned as the kinematics node plans it (:func:`demo_timeline`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from nao_coop_dynamics.control.control import computed_torque
from nao_coop_dynamics.control.tracking_terms import friction_feedforward
from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.power import power_loss
from nao_coop_dynamics.sim.plant import Plant, step_verdict
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.model.robot_config import RobotConfig
from nao_coop_kinematics.planning.reference import plan_path
from nao_coop_kinematics.planning.timeline import Timeline
from nao_coop_kinematics.schemes import Scheme


def demo_timeline(
    config: RobotConfig,
    kernel: ClosureKernel,
    scheme: Scheme,
    q_grasp: np.ndarray,
    offsets_nao: Sequence[float],
    duration: float,
    moves: int,
    dt: float,
    margin: float,
    start: float = 0.0,
) -> Timeline:
    """The kinematics node's demo: ``moves`` quintic moves of ``duration`` of the actuated joints,
    out by ``offsets_nao`` (NAO's angles) from the grasp and back, planned under ``scheme``."""
    act = scheme.actuated
    offsets = np.asarray(offsets_nao, float) * config.nao_sign[act]  # NAO -> MDH
    timeline = Timeline(q_grasp)
    q, base = np.asarray(q_grasp, float), np.asarray(q_grasp, float)[act].copy()
    for move in range(moves):
        goal = base + (offsets if move % 2 == 0 else 0.0)
        path = plan_path(kernel, scheme, q, goal, duration, dt, config.lower_mdh, config.upper_mdh, margin)
        timeline.append(start, path)
        start += path.duration
        q = path.q[-1]
    return timeline


@dataclass(frozen=True)
class LoopRun:
    """A lock-step run, one row per cycle k (the state at t[k] and what was applied after it)."""

    t: np.ndarray  # (n,)
    q: np.ndarray  # (n, 10) measured before the cycle's step
    q_ref: np.ndarray  # (n, 10)
    tau_command: np.ndarray  # (n, 10) the controller's, clamped
    tau_applied: np.ndarray  # (n, 10) what the plant's motors applied
    residual: np.ndarray  # (n,) after the step
    saturated: np.ndarray  # (n, 10) bool
    status: list[str]  # the controller's status per cycle
    controller_scheme: list[Scheme]
    plant_live: np.ndarray  # (n, 10) bool: the plant's live motors at the cycle
    verdict: list[str]  # step_verdict per cycle

    def tracking(self, start: float = 0.0) -> tuple[float, float]:
        """(rms, max) over the cycles from ``start`` of the joint-space error |q_ref - q| of all
        10 joints [rad] (the path is a full configuration; every joint should follow it)."""
        keep = self.t >= start - 1e-12
        error = np.linalg.norm(self.q_ref[keep] - self.q[keep], axis=1)
        return float(np.sqrt(np.mean(error**2))), float(error.max())

    def eta(self) -> float:
        """Eq. 48 on the applied torques over the cycles' times, by power.py's rule (the controller's)."""
        return power_loss(self.t, self.tau_applied)


def run_lockstep(
    plant: Plant,
    dynamics: ClosedLoopDynamics,
    timeline: Timeline,
    schemes: Sequence[tuple[float, Scheme]],
    kp: float,
    kd: float,
    peak: np.ndarray,
    duration: float,
    dt: float,
    friction: tuple[np.ndarray, np.ndarray] | None = None,
) -> LoopRun:
    """Run the controller against ``plant`` for ``duration`` in cycles of ``dt``.

    Args:
        plant: the plant, at its initial state; its scheme is set here.
        dynamics: the controller's CLIDM (its model of the arms and the object).
        timeline: the reference.
        schemes: [(time from which it applies, scheme)], the first at time 0.
        kp, kd: the controller's gains.
        peak: the controller's torque limits (10,).
        duration: s of plant time.
        dt: the control period (the driver's step).
        friction: (viscous, dry) per joint fed forward (control/tracking_terms.py), as the
            controller node's ``friction_feedforward``; None: none.
    """
    order = sorted(schemes, key=lambda item: item[0])
    n = int(round(duration / dt))
    rows: dict[str, list] = {
        key: []
        for key in (
            "t",
            "q",
            "q_ref",
            "tau_command",
            "tau_applied",
            "residual",
            "saturated",
            "status",
            "controller_scheme",
            "plant_live",
            "verdict",
        )
    }
    current = None
    for k in range(n):
        t = k * dt
        scheme = [s for start, s in order if start <= t + 1e-9][-1]
        if scheme != current:
            plant.set_scheme(scheme.actuated)  # the same cycle as the controller's first command under it
            current = scheme
        q, qd = plant.q, plant.qd
        q_ref, qd_ref, qdd_ref = timeline.sample(t)
        extra = None if friction is None else friction_feedforward(*friction, qd, qd_ref)
        out = computed_torque(dynamics, scheme, q, qd, q_ref, qd_ref, qdd_ref, kp, kd, peak, extra)
        step = plant.step(out.tau, dt)
        for key, value in (
            ("t", t),
            ("q", q),
            ("q_ref", q_ref),
            ("tau_command", out.tau),
            ("tau_applied", step.tau),
            ("residual", step.residual),
            ("saturated", out.saturated),
            ("status", out.status),
            ("controller_scheme", scheme),
            ("plant_live", plant.live.copy()),
            ("verdict", step_verdict(plant, step, runaway_speed=20.0)),
        ):
            rows[key].append(value)
        if rows["verdict"][-1] == "failed":
            break
    arrays = {
        key: np.array(rows[key])
        for key in ("t", "q", "q_ref", "tau_command", "tau_applied", "residual", "saturated", "plant_live")
    }
    return LoopRun(
        **arrays, status=rows["status"], controller_scheme=rows["controller_scheme"], verdict=rows["verdict"]
    )
