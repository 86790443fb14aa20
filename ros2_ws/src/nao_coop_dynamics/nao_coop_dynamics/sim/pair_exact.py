"""The exact engine for any described pair: the closed chain's own dynamics, the model the
controller is derived from (model/pair_direct_dynamics.py: Pinocchio's constrained dynamics),
integrated by RK4 at substeps of at most ``max_substep`` and projected back onto the closure
after each (positions by minimum-norm Newton steps, rates onto J_c's null space), so that the
residual stays near rounding (~1e-12) however long it runs. Pure (no ROS).

It has no joint losses: the URDF's ``<dynamics damping friction>`` are the physics engine's
(sim/mujoco/pair_plant.py with ``losses``), and the controller's feed-forward is meant for
those. The motors: ``sim/plant.motor_torque`` (the peak clamp, the live joints, the faults),
as NAO's exact plant (sim/exact.py).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from nao_coop_dynamics.model.pair_direct_dynamics import PairDirectDynamics
from nao_coop_dynamics.sim.faults import MotorFault
from nao_coop_dynamics.sim.plant import EXACT_CLOSURE_FAIL, EXACT_CLOSURE_WARN, PlantStep, damping_torque, motor_torque
from nao_coop_kinematics.closure.pair_closure import PairClosure
from nao_coop_kinematics.model.arm_pair import ArmPair

# [s] RK4's substep: two SO-101s falling freely drift 1e-5 J in 0.2 s at 1 ms, 8e-7 J at 0.5 ms
# (tests/dynamics/test_pair_exact.py: the drift falls as h^4)
MAX_SUBSTEP = 5e-4
PROJECTION_TOL, PROJECTION_ITERATIONS = 1e-13, 10


class PairExactPlant:
    """The exact plant of ``pair`` holding the object of ``model`` (a grasp of the pair: its own
    model, or a study case's).

    Args:
        pair: the arms.
        model: the model with the object held (PairDynamics' and the controller's).
        peak: each joint's peak torque [N m], description order.
        actuated: the joints with a live motor.
        faults: motor faults to inject (none by default).
        max_substep: RK4's longest substep [s].
    """

    engine = "exact"
    closure_warn = EXACT_CLOSURE_WARN
    closure_fail = EXACT_CLOSURE_FAIL

    def __init__(
        self,
        pair: ArmPair,
        model: pin.Model,
        peak: np.ndarray,
        actuated: Sequence[int],
        faults: Sequence[MotorFault] = (),
        max_substep: float = MAX_SUBSTEP,
    ):
        if not max_substep > 0:
            raise ValueError(f"max_substep must be positive, got {max_substep}")
        self.pair, self.max_substep = pair, float(max_substep)
        self.dynamics, self.closure = PairDirectDynamics(pair, model), PairClosure(pair, model)
        self.peak = np.asarray(peak, dtype=float)
        self.faults = tuple(faults)
        self.q, self.qd, self.t = pair.q_initial.copy(), np.zeros(pair.n), 0.0
        self.set_scheme(actuated)

    def set_state(self, q: np.ndarray, qd: np.ndarray) -> None:
        """The joints at (q, qd), description order (a closed state)."""
        self.q, self.qd = np.array(q, dtype=float), np.array(qd, dtype=float)

    def set_scheme(self, actuated: Sequence[int]) -> None:
        self.live = np.zeros(self.pair.n, dtype=bool)
        self.live[list(actuated)] = True

    def residual(self, q: np.ndarray | None = None) -> float:
        """The loop's closure residual at ``q`` (default: the state) [m, rad]."""
        return float(np.linalg.norm(self.closure.error(self.q if q is None else q)))

    def step(self, tau: np.ndarray, dt: float) -> PlantStep:
        """Integrate dt under the motor torques ``tau`` (held over the step), clamped at the peaks,
        zero off the live motors."""
        applied = motor_torque(tau, self.live, self.peak, self.t, self.faults)
        q, qd = self._advance(self.q, self.qd, lambda _qd: applied, dt)
        return self._settle(q, qd, dt, applied)

    def step_free(self, dt: float, damping: float, max_substep: float) -> PlantStep:
        """Advance dt with no command: every motor applies -damping qd (updated at each substep)."""
        t = self.t
        q, qd = self._advance(self.q, self.qd, lambda v: self._damping(damping, v, t), dt, max_substep)
        return self._settle(q, qd, dt, self._damping(damping, qd, t))

    def _settle(self, q: np.ndarray, qd: np.ndarray, dt: float, applied: np.ndarray) -> PlantStep:
        self.q, self.qd, self.t = q, qd, self.t + dt
        residual = self.residual(q) if np.all(np.isfinite(q)) else np.inf
        return PlantStep(q=q.copy(), qd=qd.copy(), tau=applied, residual=residual)

    def _damping(self, damping: float, qd: np.ndarray, t: float) -> np.ndarray:
        return damping_torque(damping, qd, self.faults, t)

    def _advance(self, q, qd, torque, dt: float, max_substep: float | None = None):
        if not dt > 0:
            raise ValueError(f"dt must be positive, got {dt}")
        substeps = int(np.ceil(dt / min(self.max_substep, max_substep or np.inf) - 1e-9))
        h = dt / substeps
        for _ in range(substeps):
            q, qd = self._rk4(q, qd, torque, h)
            if not (np.all(np.isfinite(q)) and np.all(np.isfinite(qd))):
                return q, qd
            q, qd = self._project(q, qd)
        return q, qd

    def _rk4(self, q, qd, torque, h: float):
        """One RK4 step of (q, qd)' = (qd, qdd(q, qd, tau)); a singular KKT system gives NaN."""

        def f(q_, qd_):
            try:
                return qd_, self.dynamics.accelerations(q_, qd_, torque(qd_)).qdd
            except (RuntimeError, ValueError):  # Pinocchio's Cholesky of a singular constraint
                return qd_, np.full_like(qd_, np.nan)

        k1 = f(q, qd)
        k2 = f(q + 0.5 * h * k1[0], qd + 0.5 * h * k1[1])
        k3 = f(q + 0.5 * h * k2[0], qd + 0.5 * h * k2[1])
        k4 = f(q + h * k3[0], qd + h * k3[1])
        q = q + h / 6.0 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        qd = qd + h / 6.0 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        return q, qd

    def _project(self, q: np.ndarray, qd: np.ndarray):
        """The nearest closed state: minimum-norm Newton steps on the positions, then the rates
        onto J_c's null space (the constraint's velocity error removed in least squares)."""
        for _ in range(PROJECTION_ITERATIONS):
            error, error_jacobian = self.closure.local_error(q)
            if np.linalg.norm(error) < PROJECTION_TOL:
                break
            q = q + np.linalg.lstsq(error_jacobian, -error, rcond=None)[0]
        jacobian = self.closure.jacobian(q)
        qd = qd - np.linalg.lstsq(jacobian, jacobian @ qd, rcond=None)[0]
        return q, qd
