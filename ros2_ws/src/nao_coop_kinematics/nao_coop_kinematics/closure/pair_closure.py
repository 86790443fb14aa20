"""The loop closure of any described pair for any scheme (eq. 7-15 for N joints and mobility m).

The actuated joints A are given; the others, D, follow: positions by Newton steps on the
closure error (log6 of the second tip seen from the grasp frame, with its exact Jacobian), rates and
accelerations from J_c qd = 0 and J_c qdd + Jdot qd = 0. J_c,D has N - m columns and rank
N - m when the scheme is regular there; it is solved in the least-squares sense, which is the
exact solve when J_c has rank 6 = N - m and stays right when the pair's J_c has a lower rank.
The drift Jdot qd is the two frames' classical accelerations at qdd = 0 (Pinocchio), exact
where the loop is closed.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.closure.pair_constraint import LWA, frame_jacobian, scaled
from nao_coop_kinematics.model.arm_pair import ArmPair
from nao_coop_kinematics.model.config_reader import ConfigError

TOLERANCE = 1e-12  # the closure error's norm (m and rad) taken as closed
MAX_STEP = 0.5  # [rad] the largest joint step of a Newton iteration (a damped step beyond)
REGULAR_SIGMA = 1e-7  # J_c,D (scaled) below this smallest singular value is singular


class PairClosureStatus(StrEnum):
    OK = "ok"
    SINGULAR = "singular"  # J_c,D degenerate on the way or at the solution
    UNREACHABLE = "unreachable"  # the error would not go below the tolerance


@dataclass(frozen=True)
class PairClosureResult:
    q: np.ndarray  # all joints [rad], description order
    status: PairClosureStatus
    residual: float
    iterations: int


class PairClosure:
    """The closure of ``pair`` on ``model`` (a grasp of the pair: its own, or ``pair.with_grasp(q)``)."""

    def __init__(self, pair: ArmPair, model: pin.Model | None = None):
        self.pair = pair
        self.model = model if model is not None else pair.model
        self.data = self.model.createData()

    def error(self, q: np.ndarray) -> np.ndarray:
        """The second tip seen from the grasp frame, as a twist in world axes (0 when closed)."""
        pin.framesForwardKinematics(self.model, self.data, self.pair.to_pinocchio(q))
        grasp = self.data.oMf[self.pair.grasp_frame]
        local = pin.log6(grasp.actInv(self.data.oMf[self.pair.tip_frames[1]])).vector
        return np.concatenate([grasp.rotation @ local[:3], grasp.rotation @ local[3:]])

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        """J_c = J_second - J_grasp at q (world axes at each frame's origin; equal to
        pair_constraint.constraint_jacobian where the loop is closed)."""
        pin.computeJointJacobians(self.model, self.data, self.pair.to_pinocchio(q))
        pin.updateFramePlacements(self.model, self.data)
        j_second = frame_jacobian(self.pair, self.data, self.pair.tip_frames[1], self.model)
        return j_second - frame_jacobian(self.pair, self.data, self.pair.grasp_frame, self.model)

    def local_error(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """log6 of the second tip in the grasp frame, and its exact Jacobian (Newton's steps
        converge quadratically on it): Jlog6(M) (J_second - Ad(M^-1) J_grasp), both local."""
        model, data, pair = self.model, self.data, self.pair
        pin.computeJointJacobians(model, data, pair.to_pinocchio(q))
        pin.updateFramePlacements(model, data)
        relative = data.oMf[pair.grasp_frame].actInv(data.oMf[pair.tip_frames[1]])
        local = pin.ReferenceFrame.LOCAL
        j_second = pin.getFrameJacobian(model, data, pair.tip_frames[1], local)[:, pair.v_index]
        j_grasp = pin.getFrameJacobian(model, data, pair.grasp_frame, local)[:, pair.v_index]
        jacobian = pin.Jlog6(relative) @ (j_second - relative.inverse().action @ j_grasp)
        return pin.log6(relative).vector, jacobian

    def dependent_sigma(self, jacobian: np.ndarray, dependent: list[int]) -> float:
        """Smallest singular value of J_c,D, linear rows by the characteristic length."""
        return float(np.linalg.svd(scaled(jacobian, self.pair.length_scale)[:, dependent], compute_uv=False)[-1])

    def solve(
        self, actuated: tuple[int, ...], q_actuated: np.ndarray, q_start: np.ndarray, iterations: int = 50
    ) -> PairClosureResult:
        """The closed configuration with the actuated joints at ``q_actuated``, from ``q_start``
        (the warm start: the branch found is the one Newton's steps lead to from there)."""
        dependent = [j for j in range(self.pair.n) if j not in actuated]
        q = np.array(q_start, dtype=float)
        q[list(actuated)] = q_actuated
        residual = np.inf
        for k in range(iterations):
            error, error_jacobian = self.local_error(q)
            residual = float(np.linalg.norm(error))
            if residual < TOLERANCE:
                return PairClosureResult(q, PairClosureStatus.OK, residual, k)
            if self.dependent_sigma(self.jacobian(q), dependent) < REGULAR_SIGMA:
                return PairClosureResult(q, PairClosureStatus.SINGULAR, residual, k)
            step = np.linalg.lstsq(error_jacobian[:, dependent], -error, rcond=None)[0]
            biggest = np.abs(step).max()
            q[dependent] += step * (MAX_STEP / biggest if biggest > MAX_STEP else 1.0)
        return PairClosureResult(q, PairClosureStatus.UNREACHABLE, residual, iterations)

    def rates(
        self, q: np.ndarray, qd_actuated: np.ndarray, actuated: tuple[int, ...], jacobian: np.ndarray | None = None
    ) -> np.ndarray:
        """All joint rates from the actuated ones: J_c,D qd_D = -J_c,A qd_A (``jacobian``: J_c at
        q when the caller has it)."""
        jacobian = self.jacobian(q) if jacobian is None else jacobian
        dependent = [j for j in range(self.pair.n) if j not in actuated]
        qd = np.zeros(self.pair.n)
        qd[list(actuated)] = qd_actuated
        rhs = -jacobian[:, list(actuated)] @ qd_actuated
        qd[dependent] = np.linalg.lstsq(jacobian[:, dependent], rhs, rcond=None)[0]
        return qd

    def drift(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Jdot qd: the relative classical acceleration of the two frames at qdd = 0."""
        zero = np.zeros(self.model.nv)
        v = zero.copy()
        v[self.pair.v_index] = qd
        pin.forwardKinematics(self.model, self.data, self.pair.to_pinocchio(q), v, zero)
        pin.updateFramePlacements(self.model, self.data)
        second = pin.getFrameClassicalAcceleration(self.model, self.data, self.pair.tip_frames[1], LWA).vector
        grasp = pin.getFrameClassicalAcceleration(self.model, self.data, self.pair.grasp_frame, LWA).vector
        return second - grasp

    def accelerations(
        self,
        q: np.ndarray,
        qd: np.ndarray,
        qdd_actuated: np.ndarray,
        actuated: tuple[int, ...],
        jacobian: np.ndarray | None = None,
    ) -> np.ndarray:
        """All joint accelerations: J_c,D qdd_D = -(J_c,A qdd_A + Jdot qd) (``jacobian``: J_c at q
        when the caller has it)."""
        jacobian = self.jacobian(q) if jacobian is None else jacobian
        dependent = [j for j in range(self.pair.n) if j not in actuated]
        qdd = np.zeros(self.pair.n)
        qdd[list(actuated)] = qdd_actuated
        rhs = -(jacobian[:, list(actuated)] @ qdd_actuated + self.drift(q, qd))
        qdd[dependent] = np.linalg.lstsq(jacobian[:, dependent], rhs, rcond=None)[0]
        return qdd


def closed_initial(pair: ArmPair) -> ArmPair:
    """The pair with its initial configuration closed for its grasp: as it is when the loop is
    closed there (a second grasp "as at the initial configuration" always is), else the closed
    configuration Newton's minimum-norm steps reach from it, within the limits.

    Raises:
        ConfigError: the loop cannot be closed from there (one line, naming grasp.second).
    """
    closure = PairClosure(pair)
    residual = float(np.linalg.norm(closure.error(pair.q_initial)))
    if residual < TOLERANCE:
        return pair
    result = closure.solve((), np.zeros(0), pair.q_initial, iterations=100)
    inside = np.all(result.q >= pair.lower) and np.all(result.q <= pair.upper)
    if result.status != PairClosureStatus.OK or not inside:
        why = "outside the joint limits" if result.status == PairClosureStatus.OK else f"residual {result.residual:.3g}"
        raise ConfigError(
            f"grasp.second: the loop cannot be closed from the initial configuration "
            f"({why}; it starts {residual:.3g} m/rad open)"
        )
    return dataclasses.replace(pair, q_initial=result.q)
