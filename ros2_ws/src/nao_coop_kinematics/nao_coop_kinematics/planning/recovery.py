"""Getting back to tracking from wherever the arms were left (a switch that saturated, a
controller outage, a hold): detection of lost tracking and the re-planned reference. Pure."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.planning.reference import PlanningError, ReferencePath, plan_path
from nao_coop_kinematics.schemes import Scheme


@dataclass
class TrackingMonitor:
    """Tracking is lost when the actuated joints are further than ``threshold`` (rad) from the
    reference for ``cycles`` cycles in a row; a single bad cycle (a switch) is not."""

    threshold: float
    cycles: int
    count: int = 0

    def update(self, error: float) -> bool:
        """One cycle's largest actuated-joint error; True once tracking is lost (then it
        counts afresh, so that a re-plan is not asked for at every cycle)."""
        self.count = self.count + 1 if error > self.threshold else 0
        if self.count >= self.cycles:
            self.count = 0
            return True
        return False


def recovery_path(
    kernel: ClosureKernel,
    scheme: Scheme,
    q_measured: np.ndarray,
    q_goal: np.ndarray,
    dt: float,
    lower: np.ndarray,
    upper: np.ndarray,
    margin: float,
    speed: float,
) -> ReferencePath | None:
    """A move from the measured configuration back to where the reference was going.

    Args:
        kernel: the compiled closure of the grasped chain.
        scheme: the active scheme (the move is planned under it).
        q_measured: the measured, closed configuration (MDH).
        q_goal: where the reference comes to rest (MDH).
        dt: the control period, s.
        lower, upper: the joint ranges (MDH).
        margin: the singularity margin the move must keep.
        speed: the largest speed of an actuated joint on the move, rad/s.

    Returns:
        The path, or None when no such move can be planned (the caller holds instead).
    """
    distance = float(np.abs(q_goal[scheme.actuated] - q_measured[scheme.actuated]).max())
    duration = max(1.0, 1.875 * distance / speed)  # a quintic's peak speed is 1.875 x its mean
    try:
        return plan_path(kernel, scheme, q_measured, q_goal[scheme.actuated], duration, dt, lower, upper, margin)
    except PlanningError:
        return None
