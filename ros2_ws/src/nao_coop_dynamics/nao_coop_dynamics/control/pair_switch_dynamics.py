"""A described pair's CLIDM (model/pair_dynamics.py) as the checks of a switch take a dynamics
(control/switching.check_switch): ``inverse(q, qd, qdd, scheme)`` giving the torques, the status
and ``min_sigma``, the margin.

The margin is the smallest singular value of N_A (N an orthonormal basis of the closed motions):
unit-free, the cosine of the largest angle between a closed motion and the actuated joints'
space, the one control/pair_auto_choice.py keeps too. NAO's is the sigma of J_s,dep; both
vanish at the same configurations (N_A loses rank exactly when a closed motion leaves the
actuated joints still, that is when J_s,dep does), but their values differ: a ``singularity_margin``
means "this far from singular" in each robot's own measure.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from nao_coop_dynamics.model.clidm import DynamicsStatus
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_kinematics.schemes import JointSet


@dataclass(frozen=True)
class SwitchTorques:
    """What check_switch reads of a solve: tau [N m] (N,), its status, the margin (smallest
    singular value of N_A; 0 at a special configuration)."""

    tau: np.ndarray
    status: DynamicsStatus
    min_sigma: float


class PairSwitchDynamics:
    """The CLIDM of a described pair for m-joint schemes.

    Args:
        dynamics: the pair's CLIDM (the description's object held).
        m: the closed chain's mobility: a scheme's motors.
    """

    def __init__(self, dynamics: PairDynamics, m: int):
        self.dynamics, self.m = dynamics, int(m)

    def inverse(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, scheme: JointSet) -> SwitchTorques:
        """The torques of ``scheme`` (its ``joints``, description order) for the closed motion (q, qd, qdd).

        Returns:
            The torques, SINGULAR (NaN torques) where N_A loses rank or where J_c's rank is not
            N - m (a special configuration: no basis of m closed motions, so no finite torque
            can be named).
        """
        try:
            result = self.dynamics.inverse(q, qd, qdd, tuple(scheme.joints), self.m)
        except ValueError:  # PairDynamics.basis: a special configuration
            return SwitchTorques(np.full(self.dynamics.pair.n, np.nan), DynamicsStatus.SINGULAR, 0.0)
        return SwitchTorques(result.tau, result.status, result.sigma)
