"""Reference paths of the closed chain: quintic moves of the actuated joints (Appendix C),
the other joints by closure at every sample. Pure.

A path is planned under one scheme and stored as the full configuration q(t) (all 10
joints, with rates and accelerations), so that after a scheme switch the same physical
motion is tracked by the new scheme's actuated joints.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.schemes import Scheme


def quintic(t: np.ndarray, t_final: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """r(t) of Appendix C and its derivatives: 0 -> 1 with zero rate and acceleration at both ends."""
    s = np.clip(np.asarray(t, float) / t_final, 0.0, 1.0)
    r = 10 * s**3 - 15 * s**4 + 6 * s**5
    rd = (30 * s**2 - 60 * s**3 + 30 * s**4) / t_final
    rdd = (60 * s - 180 * s**2 + 120 * s**3) / t_final**2
    return r, rd, rdd


class PlanningError(ValueError):
    """A goal that cannot be followed under the scheme; the message says why."""


@dataclass(frozen=True)
class ReferencePath:
    t: np.ndarray  # (n,) times from the path's start, s
    q: np.ndarray  # (n, 10) MDH angles
    qd: np.ndarray
    qdd: np.ndarray
    min_sigma: float

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The reference at time t from the start (nearest sample; the end holds at rest)."""
        if t >= self.t[-1]:
            return self.q[-1], np.zeros_like(self.q[-1]), np.zeros_like(self.q[-1])
        k = int(np.clip(np.searchsorted(self.t, t), 0, len(self.t) - 1))
        return self.q[k], self.qd[k], self.qdd[k]


STOP_MARGIN = 0.01  # [rad] a path keeps this far from the joint stops (the plant's stops are the ranges' ends)


def plan_path(
    kernel: ClosureKernel,
    scheme: Scheme,
    q_start: np.ndarray,
    q_act_goal: np.ndarray,
    duration: float,
    dt: float,
    lower: np.ndarray,
    upper: np.ndarray,
    min_sigma: float,
    branch_jump: float = 0.2,
    stop_margin: float = STOP_MARGIN,
) -> ReferencePath:
    """Plan the quintic move of the actuated joints from ``q_start`` to ``q_act_goal``.

    The closure and the rates of every sample come from one compiled call
    (ClosureKernel.solve_path); the checks below read its arrays, sample by sample in time
    order, so the first reason found is the earliest.

    Raises PlanningError when the path cannot be followed: a closure failure, a jump to
    another closure branch, the joint ranges left, a joint going nearer its stop than
    ``stop_margin`` (deeper than it starts: a path from a pose at a stop may lead away from it;
    a passive joint riding along a stop would fight the closure), or J_s,dep coming nearer a
    singularity than ``min_sigma`` (the unit-free measure of ``closure.dependent_sigma``).
    """
    if duration <= 0 or dt <= 0:
        raise PlanningError(f"duration and dt must be positive (got {duration}, {dt})")
    act = scheme.actuated
    steps = max(2, int(round(duration / dt)) + 1)
    t = np.linspace(0.0, duration, steps)
    r, rd, rdd = quintic(t, duration)
    q_start = np.asarray(q_start, float)
    delta = np.asarray(q_act_goal, float) - q_start[act]
    path = kernel.solve_path(
        scheme, q_start[act] + np.outer(r, delta), q_start, t[1] - t[0], np.outer(rd, delta), np.outer(rdd, delta)
    )
    previous = np.vstack([q_start, path.q[:-1]])
    with np.errstate(invalid="ignore"):  # the rows after a failure are NaN
        jumped = np.abs(path.q - previous).max(axis=1) > branch_jump
        outside = (path.q < lower - 1e-9) | (path.q > upper + 1e-9)
        depth = np.maximum(lower + stop_margin - path.q, path.q - (upper - stop_margin))
        start_depth = np.maximum(lower + stop_margin - q_start, q_start - (upper - stop_margin))
        at_stop = depth > np.maximum(start_depth, 0.0) + 1e-9
        near = path.sigma < min_sigma
    for k in range(steps):
        if k == path.solved:
            raise PlanningError(f"closure {path.status[k]} at t = {t[k]:.3f} s under {scheme}")
        if jumped[k]:
            raise PlanningError(f"jump to another closure branch at t = {t[k]:.3f} s under {scheme}")
        if outside[k].any():
            joints = [int(j) + 1 for j in np.flatnonzero(outside[k])]
            raise PlanningError(f"leaves the joint ranges at t = {t[k]:.3f} s (joints {joints})")
        if at_stop[k].any():
            joints = [int(j) + 1 for j in np.flatnonzero(at_stop[k])]
            raise PlanningError(
                f"comes within {stop_margin:g} rad of a joint stop at t = {t[k]:.3f} s (joints {joints})"
            )
        if near[k]:
            raise PlanningError(
                f"comes within {path.sigma[k]:.2e} of a singularity of {scheme} at "
                f"t = {t[k]:.3f} s (margin {min_sigma:.2e})"
            )
    return ReferencePath(t=t, q=path.q, qd=path.qd, qdd=path.qdd, min_sigma=float(path.sigma.min()))
