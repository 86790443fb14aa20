"""The kinematics node's closure for a described pair: :class:`PairClosureKernel` answers what
the node asks of NAO's compiled ClosureKernel (closure_kernel.py: ``residual``, ``sigma``,
``closure_state``, ``solve_path``), computed by the pair's closure in Python (pair_closure.py).

So the node's planner, recovery and passive-joint solve (planning/reference.py,
planning/recovery.py, runtime/passive_joints.py) run unchanged on any pair; only the speed
differs (about 0.3-1 ms per solve against NAO's compiled 20 us), which a 100 Hz cycle affords.
The statuses are the closure's own (ClosureStatus: ok, singular, unreachable).
"""

from __future__ import annotations

import numpy as np

from nao_coop_kinematics.closure.closure import ClosureStatus
from nao_coop_kinematics.closure.closure_kernel import ClosureState, PathClosure
from nao_coop_kinematics.closure.pair_closure import PairClosure, PairClosureStatus
from nao_coop_kinematics.model.arm_pair import ArmPair

STATUS = {s: ClosureStatus(s.value) for s in PairClosureStatus}


class PairClosureKernel:
    """The closure of a described pair at its own grasp, as the kinematics node calls it.

    Args:
        pair: the arms, their loop closed at ``pair.q_initial`` (closed_initial).
    """

    def __init__(self, pair: ArmPair):
        self.pair, self.closure = pair, PairClosure(pair)

    def residual(self, q: np.ndarray) -> float:
        """The closure error's norm at q (m and rad)."""
        return float(np.linalg.norm(self.closure.error(q)))

    def sigma(self, q: np.ndarray, scheme) -> float:
        """Smallest singular value of J_c,D at q (linear rows by the pair's length scale)."""
        return self.closure.dependent_sigma(self.closure.jacobian(q), scheme.dependent)

    def closure_state(self, scheme, q_act: np.ndarray, qd_act: np.ndarray, q_warm: np.ndarray) -> ClosureState:
        """The dependent joints by closure from ``q_warm``, then all rates (NaN unless ok).

        Args:
            scheme: the actuated set (``actuated``, ``dependent``).
            q_act, qd_act: the actuated joints' positions and rates.
            q_warm: the Newton start (all joints).
        """
        solved = self.closure.solve(tuple(scheme.actuated), q_act, q_warm)
        status = STATUS[solved.status]
        jacobian = self.closure.jacobian(solved.q)  # once, for the margin and the rates
        sigma = self.closure.dependent_sigma(jacobian, scheme.dependent)
        qd = np.full(self.pair.n, np.nan)
        if status == ClosureStatus.OK:
            qd = self.closure.rates(solved.q, np.asarray(qd_act, float), tuple(scheme.actuated), jacobian)
        return ClosureState(solved.q, qd, solved.residual, solved.iterations, status, sigma)

    def solve_path(
        self,
        scheme,
        q_act: np.ndarray,
        q_start: np.ndarray,
        dt: float,
        qd_act: np.ndarray | None = None,
        qdd_act: np.ndarray | None = None,
    ) -> PathClosure:
        """The closure at every sample of a path of actuated positions, each warm-started from
        the last (and its first-order prediction); it ends at the first sample not solved.

        Args:
            scheme: the actuated set.
            q_act: (samples, m) actuated positions at the step ``dt`` [s].
            q_start: the closed configuration the path starts from.
            qd_act, qdd_act: (samples, m) their rates and accelerations: all joints' are
                solved too (give both or neither).
        """
        if (qd_act is None) != (qdd_act is None):
            raise ValueError("qd_act and qdd_act: give both or neither")
        act, closure, n = tuple(scheme.actuated), self.closure, self.pair.n
        samples = len(q_act)
        q = np.full((samples, n), np.nan)
        qd = None if qd_act is None else np.full((samples, n), np.nan)
        qdd = None if qdd_act is None else np.full((samples, n), np.nan)
        residual, sigma = np.full(samples, np.nan), np.full(samples, np.nan)
        iterations, statuses = np.zeros(samples, dtype=int), []
        warm, rate = np.asarray(q_start, float).copy(), np.zeros(n)
        solved = samples
        for k in range(samples):
            result = closure.solve(act, q_act[k], warm + rate * dt)
            status = STATUS[result.status]
            statuses.append(status)
            residual[k], iterations[k] = result.residual, result.iterations
            if status != ClosureStatus.OK:
                solved = k
                break
            jacobian = closure.jacobian(result.q)  # once per sample: the margin, the rates, the accelerations
            q[k], sigma[k] = result.q, closure.dependent_sigma(jacobian, scheme.dependent)
            if qd is not None:
                qd[k] = closure.rates(result.q, qd_act[k], act, jacobian)
                qdd[k] = closure.accelerations(result.q, qd[k], qdd_act[k], act, jacobian)
            rate = (result.q - warm) / dt
            warm = result.q
        statuses += [ClosureStatus.UNREACHABLE] * (samples - len(statuses))
        return PathClosure(q, qd, qdd, residual, sigma, iterations, tuple(statuses), solved)
