"""Direct dynamics of the closed chain in full coordinates, and its integration.

Not the reduced form in actuated coordinates (singular at the actuation singularities of
the scheme although the physics is not): the 10 joint accelerations and the constraint
force lambda (a wrench in world axes at the grasp) solve the KKT system

    [ M    J_s^T ] [ qdd     ]   [ tau - h        ]
    [ J_s  0     ] [ -lambda ] = [ -Jdot_s qd     ]

with M and h = C qd + g from Pinocchio (CRBA, nonLinearEffects) and tau the torques of
the actuated joints (zero, or friction, on the passive ones). The integrator is RK4 on
(q, qd) followed by a projection back onto the closure manifold: positions by Gauss-Newton
(least-norm steps, J_s J_s^T solves) and rates onto the null space of J_s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from nao_coop_dynamics.model.clidm import PassiveFriction
from nao_coop_kinematics.closure.closure import ClosedChain


@dataclass(frozen=True)
class KktSolution:
    qdd: np.ndarray
    constraint_force: np.ndarray  # lambda, 6 values [force; moment] on frame 10, world axes


class ClosedChainDynamics:
    """Forward dynamics of the grasped model under given joint torques."""

    def __init__(self, model: pin.Model, friction: PassiveFriction | None = None, passive: np.ndarray | None = None):
        self.model = model
        self.data = model.createData()
        self.chain = ClosedChain(model)
        self.friction = friction or PassiveFriction()
        # which joints are passive (friction applies there only); all actuated by default
        self.passive = np.zeros(model.nv, dtype=bool) if passive is None else np.asarray(passive, bool)

    def accelerations(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> KktSolution:
        mass = pin.crba(self.model, self.data, q)
        mass = np.triu(mass) + np.triu(mass, 1).T  # CRBA fills the upper triangle
        bias = pin.nonLinearEffects(self.model, self.data, q, qd)
        applied = np.array(tau, dtype=float, copy=True)
        if self.friction.active:
            applied[self.passive] += self.friction.torque(qd[self.passive])
        constraint = self.chain.constraint_jacobian(q)
        drift = self.chain.drift(q, qd)
        n = self.model.nv
        kkt = np.zeros((n + 6, n + 6))
        kkt[:n, :n] = mass
        kkt[:n, n:] = constraint.T
        kkt[n:, :n] = constraint
        solution = np.linalg.solve(kkt, np.concatenate([applied - bias, -drift]))
        return KktSolution(qdd=solution[:n], constraint_force=-solution[n:])

    # ------------------------------------------------------------------ integration
    def project(
        self, q: np.ndarray, qd: np.ndarray, tol: float = 1e-13, max_iterations: int = 10
    ) -> tuple[np.ndarray, np.ndarray, float]:
        """Closest closed state: positions by least-norm Gauss-Newton, rates onto null(J_s)."""
        q = np.array(q, dtype=float, copy=True)
        for _ in range(max_iterations):
            error = self.chain.closure_error(q)
            if np.linalg.norm(error) < tol:
                break
            rotation = self.chain.data.oMf[self.chain.frame_11].rotation
            world_error = np.concatenate([rotation @ error[:3], rotation @ error[3:]])
            constraint = self.chain.constraint_jacobian_at_current()
            q -= constraint.T @ np.linalg.solve(constraint @ constraint.T, world_error)
        residual = self.chain.residual(q)
        constraint = self.chain.constraint_jacobian_at_current()
        qd = qd - constraint.T @ np.linalg.solve(constraint @ constraint.T, constraint @ qd)
        return q, qd, residual

    def step(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray, float]:
        """One RK4 step of length dt under constant tau, then the projection.
        Returns (q, qd, closure residual after the projection)."""

        def derivative(q_k, qd_k):
            return qd_k, self.accelerations(q_k, qd_k, tau).qdd

        k1q, k1v = derivative(q, qd)
        k2q, k2v = derivative(q + 0.5 * dt * k1q, qd + 0.5 * dt * k1v)
        k3q, k3v = derivative(q + 0.5 * dt * k2q, qd + 0.5 * dt * k2v)
        k4q, k4v = derivative(q + dt * k3q, qd + dt * k3v)
        q_next = q + dt / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q)
        qd_next = qd + dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v)
        return self.project(q_next, qd_next)
