"""Reference paths of the closed chain: quintic moves of the actuated joints (Appendix C),
the other joints by closure at every sample. Pure.

A path is planned under one scheme and stored as the full configuration q(t) (all 10
joints, with rates and accelerations), so that after a scheme switch the same physical
motion is tracked by the new scheme's actuated joints.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .closure import ClosedChain, ClosureError
from .schemes import Scheme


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
            return self.q[-1], np.zeros(10), np.zeros(10)
        k = int(np.clip(np.searchsorted(self.t, t), 0, len(self.t) - 1))
        return self.q[k], self.qd[k], self.qdd[k]


def plan_path(
    chain: ClosedChain,
    scheme: Scheme,
    q_start: np.ndarray,
    q_act_goal: np.ndarray,
    duration: float,
    dt: float,
    lower: np.ndarray,
    upper: np.ndarray,
    min_sigma: float,
    branch_jump: float = 0.2,
) -> ReferencePath:
    """Plan the quintic move of the actuated joints from ``q_start`` to ``q_act_goal``.

    Raises PlanningError when the path cannot be followed: a closure failure, a jump to
    another closure branch, NAO's joint ranges left, or J_s,dep coming nearer a singularity
    than ``min_sigma`` (the unit-free measure of ``closure.dependent_sigma``).
    """
    if duration <= 0 or dt <= 0:
        raise PlanningError(f"duration and dt must be positive (got {duration}, {dt})")
    act = scheme.actuated
    steps = max(2, int(round(duration / dt)) + 1)
    t = np.linspace(0.0, duration, steps)
    r, rd, rdd = quintic(t, duration)
    delta = np.asarray(q_act_goal, float) - q_start[act]
    q_all, qd_all, qdd_all = np.zeros((steps, 10)), np.zeros((steps, 10)), np.zeros((steps, 10))
    q = np.array(q_start, float)
    worst = np.inf
    for k in range(steps):
        solved = chain.solve_positions(scheme, q_start[act] + r[k] * delta, q)
        if not solved.ok:
            raise PlanningError(f"closure {solved.status} at t = {t[k]:.3f} s under {scheme}")
        if np.abs(solved.q - q).max() > branch_jump:
            raise PlanningError(f"jump to another closure branch at t = {t[k]:.3f} s under {scheme}")
        q = solved.q
        if np.any(q < lower - 1e-9) or np.any(q > upper + 1e-9):
            outside = [j + 1 for j in range(10) if not lower[j] - 1e-9 <= q[j] <= upper[j] + 1e-9]
            raise PlanningError(f"leaves the joint ranges at t = {t[k]:.3f} s (joints {outside})")
        if solved.min_sigma < min_sigma:
            raise PlanningError(
                f"comes within {solved.min_sigma:.2e} of a singularity of {scheme} at "
                f"t = {t[k]:.3f} s (margin {min_sigma:.2e})"
            )
        worst = min(worst, solved.min_sigma)
        try:
            qd = chain.velocities(q, scheme, rd[k] * delta)
            qdd = chain.accelerations(q, qd, scheme, rdd[k] * delta)
        except ClosureError as error:
            raise PlanningError(str(error)) from None
        q_all[k], qd_all[k], qdd_all[k] = q, qd, qdd
    return ReferencePath(t=t, q=q_all, qd=qd_all, qdd=qdd_all, min_sigma=float(worst))
