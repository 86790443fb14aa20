"""Loop closure of the two-arm chain (eq. 2, 7-15), for any actuation scheme.

The closure is ``0T11(q) = 0T10(q)``: frame 11 (on link 5, placed at the grasp) and
frame 10 (the left hand) coincide. For a scheme, the 4 actuated joints are given and the
other 6 (the paper's passive q_p and cut q_c together) are the dependent set, so every
one of the 210 schemes, joint 10 actuated or not, is one formulation:

- J_s = [J_s,act  J_s,dep] is the 6x10 constraint Jacobian of eq. 7,
  ``J_s = J_10 - J_11`` (twists of the two frames, world axes, at their common origin);
- qd_dep = -J_s,dep^-1 J_s,act qd_act (eq. 10-11), by a linear solve;
- qdd_dep from J_s qdd + Jdot_s qd = 0 (eq. 9);
- J_act = J_obj,act + J_obj,dep W (eq. 14-15), W = -J_s,dep^-1 J_s,act.

Twists are in Pinocchio's order, [linear; angular]. The residual is the norm of
log6(11T10) (metres and radians).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.closure.linalg import singular_values, solve
from nao_coop_kinematics.model.model import GRASP_FRAME
from nao_coop_kinematics.model.units import LENGTH_SCALE
from nao_coop_kinematics.schemes import Scheme

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
LOCAL = pin.ReferenceFrame.LOCAL

# Below this smallest singular value of J_s,dep (its linear rows divided by LENGTH_SCALE,
# so dimensionless) the dependent joints are not determined by the actuated ones.
SINGULAR_SIGMA = 1e-7


def dependent_sigma(constraint: np.ndarray, dependent: list[int] | tuple[int, ...]) -> float:
    """Smallest singular value of J_s,dep, linear rows divided by the characteristic length
    (Pinocchio order: linear rows first), so that it does not depend on the unit of length."""
    dep = constraint[:, list(dependent)].copy()
    dep[:3] /= LENGTH_SCALE
    return float(singular_values(dep)[-1])


class ClosureStatus(StrEnum):
    """The outcome of a position solve."""

    OK = "ok"
    SINGULAR = "singular"  # J_s,dep degenerate at the solution
    UNREACHABLE = "unreachable"  # the residual would not go below the tolerance


class ClosureError(RuntimeError):
    """A closure problem that has no regular solution (singular J_s,dep)."""


@dataclass(frozen=True)
class ClosureResult:
    """Outcome of a position solve (see :class:`ClosureStatus`)."""

    q: np.ndarray
    residual: float
    iterations: int
    status: ClosureStatus
    min_sigma: float

    @property
    def ok(self) -> bool:
        return self.status == ClosureStatus.OK


class ClosedChain:
    """The closed chain of a grasped model (one with frame ``mdh_11``).

    Holds Pinocchio's workspace (``data``); every method takes and returns arrays.
    """

    def __init__(self, model: pin.Model):
        self.model = model
        self.data = model.createData()
        self.frame_10 = model.getFrameId("mdh_10")
        self.frame_11 = model.getFrameId(GRASP_FRAME)
        if self.frame_11 >= model.nframes:
            raise ValueError(f"the model has no frame {GRASP_FRAME}: build it with model.with_grasp")

    # ------------------------------------------------------------------ positions
    def _update(self, q: np.ndarray) -> None:
        pin.computeJointJacobians(self.model, self.data, q)  # also does the forward kinematics
        pin.updateFramePlacements(self.model, self.data)

    def closure_error(self, q: np.ndarray) -> np.ndarray:
        """log6(11T10) at q, [linear; angular] in frame 11: zero when the loop is closed."""
        self._update(q)
        return self._error()

    def _error(self) -> np.ndarray:
        error = self.data.oMf[self.frame_11].actInv(self.data.oMf[self.frame_10])
        return pin.log6(error).vector

    def residual(self, q: np.ndarray) -> float:
        return float(np.linalg.norm(self.closure_error(q)))

    def project(
        self, q: np.ndarray, free: np.ndarray | None = None, tol: float = 1e-13, max_iterations: int = 20
    ) -> np.ndarray:
        """The closed configuration nearest ``q``, moving only the ``free`` joints (default all):
        least-norm Gauss-Newton steps. The workspace holds the result afterwards.

        Args:
            q: a configuration near the closure (MDH).
            free: (10,) bool, the joints that may move.
            tol: the closure residual to reach.
            max_iterations: of Gauss-Newton.

        Returns:
            The projected configuration.
        """
        q = np.array(q, dtype=float, copy=True)
        free = np.ones(len(q), bool) if free is None else np.asarray(free, bool)
        for _ in range(max_iterations):
            if np.linalg.norm(self.closure_error(q)) < tol:
                break
            q[free] -= np.linalg.lstsq(self.constraint_jacobian_at_current()[:, free], self._world_error(), rcond=None)[
                0
            ]
        return q

    def _error_jacobian(self) -> np.ndarray:
        """d log6(11T10) / dq (6x10), exact: Jlog6 times the relative body twist."""
        m10, m11 = self.data.oMf[self.frame_10], self.data.oMf[self.frame_11]
        j10 = pin.getFrameJacobian(self.model, self.data, self.frame_10, LOCAL)
        j11 = pin.getFrameJacobian(self.model, self.data, self.frame_11, LOCAL)
        relative = m10.actInv(m11)  # 10T11
        body_twist = j10 - relative.toActionMatrix() @ j11
        return pin.Jlog6(m11.actInv(m10)) @ body_twist

    def _world_error(self) -> np.ndarray:
        """log6(11T10) with both parts turned into world axes: the quantity J_s maps to
        (to first order in the error, which is all Newton needs near the solution)."""
        error = self._error()
        rotation = self.data.oMf[self.frame_11].rotation
        return np.concatenate([rotation @ error[:3], rotation @ error[3:]])

    def solve_positions(
        self, scheme: Scheme, q_act: np.ndarray, q_warm: np.ndarray, tol: float = 1e-12, max_iterations: int = 50
    ) -> ClosureResult:
        """Solve eq. 2 for the dependent joints by damped Newton from a warm start.

        ``q_warm`` (10 values) is the starting point; its actuated entries are replaced
        by ``q_act``. Each step is a Newton step on J_s,dep (cheap: the Jacobian of the
        closure error up to terms of the order of the error); when it fails to reduce the
        error, Levenberg-Marquardt steps on the exact Jacobian of log6 take over.
        Never returns a silently wrong answer: ``status`` says whether the residual went
        below ``tol`` and whether J_s,dep is regular there.
        """
        actuated, dependent = scheme.actuated, scheme.dependent
        q = np.array(q_warm, dtype=float, copy=True)
        q[actuated] = q_act
        self._update(q)
        error = self._error()
        norm = float(np.sqrt(error @ error))
        damping = 0.0  # 0: plain Newton; > 0: Levenberg-Marquardt
        iterations = 0
        while norm > tol and iterations < max_iterations:
            iterations += 1
            trial = q.copy()
            try:
                if damping == 0.0:
                    jacobian = self.constraint_jacobian_at_current()[:, dependent]
                    trial[dependent] -= solve(jacobian, self._world_error())
                else:
                    jacobian = self._error_jacobian()[:, dependent]
                    trial[dependent] += solve(jacobian.T @ jacobian + damping * np.eye(6), -jacobian.T @ error)
            except np.linalg.LinAlgError:
                damping = max(damping * 100.0, 1e-9)
                continue
            self._update(trial)
            trial_error = self._error()
            trial_norm = float(np.sqrt(trial_error @ trial_error))
            if trial_norm < norm:
                q, error, norm = trial, trial_error, trial_norm
                damping = damping * 0.1 if damping > 1e-12 else 0.0
            else:
                damping = max(damping * 100.0, 1e-9)
                self._update(q)
                if damping > 1e6:
                    break
        # the workspace holds q here (the last accepted iterate)
        sigma = dependent_sigma(self.constraint_jacobian_at_current(), dependent)
        if norm > tol:
            status = ClosureStatus.UNREACHABLE
        elif sigma < SINGULAR_SIGMA:
            status = ClosureStatus.SINGULAR
        else:
            status = ClosureStatus.OK
        return ClosureResult(q=q, residual=norm, iterations=iterations, status=status, min_sigma=sigma)

    def joint_axes(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray], np.ndarray]:
        """Joint axes (10x3, unit z of each MDH frame), a point on each (10x3, the frame
        origins), the points A1, B1, A2, B2 of Section 2, and the object origin, in frame 0.

        A is the U-joint centre (origin of frames 1-2), B the S-joint centre (origin of
        frames 3-4, where axes 3, 4, 5 meet)."""
        self._update(q)
        placements = [self.data.oMi[j] for j in range(1, 11)]
        axes = np.array([m.rotation[:, 2] for m in placements])
        points = np.array([m.translation for m in placements])
        named = {"A1": points[0], "B1": points[3], "A2": points[5], "B2": points[8]}
        return axes, points, named, self.data.oMf[self.frame_10].translation.copy()

    # ------------------------------------------------------------------ Jacobians
    def constraint_jacobian(self, q: np.ndarray) -> np.ndarray:
        """J_s (eq. 7), 6x10: J_s qd is the twist of frame 10 relative to frame 11."""
        self._update(q)
        return self.constraint_jacobian_at_current()

    def constraint_jacobian_at_current(self) -> np.ndarray:
        j10 = pin.getFrameJacobian(self.model, self.data, self.frame_10, LWA)
        j11 = pin.getFrameJacobian(self.model, self.data, self.frame_11, LWA)
        return j10 - j11

    def object_jacobian(self, q: np.ndarray) -> np.ndarray:
        """The object's twist (frame 10 = frame 11), world axes, 6x10: J_obj qd.

        Eq. 12 averages the two hands' Jacobians; on the closure manifold both give the
        same twist, so frame 10's own Jacobian is used.
        """
        self._update(q)
        return pin.getFrameJacobian(self.model, self.data, self.frame_10, LWA).copy()

    def drift(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Jdot_s qd (eq. 9): relative classical acceleration of the frames at qdd = 0."""
        pin.forwardKinematics(self.model, self.data, q, qd, np.zeros(self.model.nv))
        a10 = pin.getFrameClassicalAcceleration(self.model, self.data, self.frame_10, LWA).vector
        a11 = pin.getFrameClassicalAcceleration(self.model, self.data, self.frame_11, LWA).vector
        return a10 - a11

    # ------------------------------------------------------------------ rates
    def dependency_matrix(self, q: np.ndarray, scheme: Scheme) -> np.ndarray:
        """W = d q_dep / d q_act = -J_s,dep^-1 J_s,act (6x4), by a linear solve.

        Raises ClosureError where J_s,dep is singular for this scheme.
        """
        constraint = self.constraint_jacobian(q)
        return self._dependency(constraint, scheme)

    @staticmethod
    def _dependency(constraint: np.ndarray, scheme: Scheme) -> np.ndarray:
        sigma = dependent_sigma(constraint, scheme.dependent)
        if sigma < SINGULAR_SIGMA:
            raise ClosureError(f"J_s,dep singular for {scheme} (smallest singular value {sigma:.2e})")
        return -solve(constraint[:, scheme.dependent], constraint[:, scheme.actuated])

    def velocities(self, q: np.ndarray, scheme: Scheme, qd_act: np.ndarray) -> np.ndarray:
        """All 10 joint rates from the actuated ones (eq. 10-11)."""
        qd = np.zeros(self.model.nv)
        qd[scheme.actuated] = qd_act
        qd[scheme.dependent] = self.dependency_matrix(q, scheme) @ np.asarray(qd_act, float)
        return qd

    def accelerations(self, q: np.ndarray, qd: np.ndarray, scheme: Scheme, qdd_act: np.ndarray) -> np.ndarray:
        """All 10 joint accelerations from the actuated ones (eq. 9):
        J_s,dep qdd_dep = -(J_s,act qdd_act + Jdot_s qd)."""
        constraint = self.constraint_jacobian(q)
        dep, act = scheme.dependent, scheme.actuated
        self._dependency(constraint, scheme)  # raises at a singularity
        drift = self.drift(q, qd)
        qdd = np.zeros(self.model.nv)
        qdd[act] = qdd_act
        qdd[dep] = solve(constraint[:, dep], -(constraint[:, act] @ np.asarray(qdd_act, float) + drift))
        return qdd

    def actuated_jacobian(self, q: np.ndarray, scheme: Scheme) -> np.ndarray:
        """J_act (eq. 14-15), 6x4: object twist from the actuated joint rates."""
        w = self.dependency_matrix(q, scheme)
        j_obj = self.object_jacobian(q)
        return j_obj[:, scheme.actuated] + j_obj[:, scheme.dependent] @ w
