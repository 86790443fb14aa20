"""The compiled kernel of the closed chain: the hot paths, one Python call per path or cycle.

:class:`Kernel` wraps ``nao_coop_native.Chain`` (C++, the colcon package ``nao_coop_native``:
``src/core/chain.hpp`` and its parts, against Pinocchio's C++ API). Its model is the caller's
``pin.Model`` itself, carried across by ``saveToString`` / ``loadFromString``, so both sides
hold the same robot (tests/dynamics/test_kernel.py checks it). Results come back as bound
structs with named fields (``nao_coop_native.PathOutcome``, ...), turned here into the typed
results below. The Python modules it mirrors are the
readable reference it is tested against, not a second path for users:

- the closure (``solve_positions``, ``rates``, ``closure_state``, ``solve_path``): as
  :class:`~nao_coop_kinematics.closure.closure_kernel.ClosureKernel`, on the chain's own closure;
- :meth:`Kernel.inverse`: ``ClosedLoopDynamics.inverse`` (CLIDM, eq. 44-47);
- :meth:`Kernel.evaluate_path`: ``PathEvaluator.evaluate_reference`` (closure, CLIDM, eta of eq. 48);
- :meth:`Kernel.control_cycle`: ``control.computed_torque``, the controller's cycle;
- :meth:`Kernel.inverse_path`: the same at every sample of a path, in one call;
- :meth:`Kernel.redundant_path_arrays`: ``redundant_study.path_arrays_reference`` (the motion
  basis and the internal wrench model along a path, for the k-motor distribution);
- :meth:`Kernel.accelerations` and :meth:`Kernel.step`: ``ClosedChainDynamics`` (KKT, RK4 +
  projection); :meth:`Kernel.accelerations_path` evaluates the KKT at many states.

Singularity measure: as ClosureKernel (sigma of J_s,dep from its Gram matrix, an SVD near the
thresholds).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import nao_coop_native
import numpy as np
import pinocchio as pin

from nao_coop_dynamics.model.clidm import NEAR_SINGULAR_SIGMA, ClidmResult, DynamicsStatus, PassiveFriction
from nao_coop_dynamics.model.path_status import PathStatus
from nao_coop_kinematics.closure.closure import SINGULAR_SIGMA
from nao_coop_kinematics.closure.closure_kernel import FRAME_10, ClosureKernel, status_table
from nao_coop_kinematics.model.model import GRASP_FRAME, GraspedObject
from nao_coop_kinematics.model.units import LENGTH_SCALE
from nao_coop_kinematics.schemes import Scheme

DYNAMICS_STATUS = status_table(nao_coop_native.DynamicsStatus, DynamicsStatus)
PATH_STATUS = status_table(nao_coop_native.PathStatus, PathStatus)

ZERO_TORQUES = np.zeros(10)  # no torque added to the tree's (read only)
ZERO_TORQUES.flags.writeable = False


class ControlCycle(NamedTuple):
    """One control cycle: tau (10, zero on passive joints, clamped at the peak torque),
    which joints saturated, |q_ref - q| over the actuated joints (rad), status ("ok",
    "near_singular", "singular": then tau is zero) and sigma of J_s,dep. A NamedTuple: built at
    every cycle, a third of a frozen dataclass's cost."""

    tau: np.ndarray
    saturated: np.ndarray
    tracking_error: float
    status: str
    sigma: float


@dataclass(frozen=True)
class PathOutcome:
    """The study's evaluation of one path (see trajectory.PathResult for the meaning)."""

    status: str
    failed_sample: int  # sample index of a closure failure or jump, -1 otherwise
    jump: float  # size of the jump (rad)
    end_on_other_branch: bool
    near_singular: bool
    out_of_range: bool
    min_sigma: float
    eta: float
    peak_exceeded: bool
    nominal_exceeded: bool
    speed_exceeded: bool
    max_torque_ratio: float
    samples: dict[str, np.ndarray] | None  # q, qd, qdd, tau (samples, 10) when asked for
    # the redundant study's arrays when asked for: basis (samples, 10, 4), and with the
    # internal model offset (samples, 6) and left_map (samples, 6, 10) (else None, None), as
    # Kernel.redundant_path_arrays returns them
    redundant: tuple[np.ndarray, np.ndarray | None, np.ndarray | None] | None = None


def _shaped(
    basis: np.ndarray, offset: np.ndarray | None, left_map: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None]:
    """The redundant study's arrays as the native rows hold them, reshaped per sample:
    basis (samples, 10, 4), offset (samples, 6), left_map (samples, 6, 10) (None without the model)."""
    samples = basis.shape[0]
    return basis.reshape(samples, 10, 4), offset, None if left_map is None else left_map.reshape(samples, 6, 10)


def _inertia(grasped: GraspedObject | None) -> tuple | None:
    """The object's inertia as the native calls take it: (mass, lever, rotational), or None."""
    if grasped is None:
        return None
    body = grasped.as_pinocchio()
    return (body.mass, np.asarray(body.lever, float), np.asarray(body.inertia, float))


class Kernel(ClosureKernel):
    """The compiled closed chain of one grasped model (frames ``mdh_10`` and ``mdh_11``): the
    closure of :class:`~nao_coop_kinematics.closure.closure_kernel.ClosureKernel`, and the dynamics.

    Args:
        model: a grasped model (``nao_coop_kinematics.model.model.with_grasp``).
    """

    def __init__(self, model: pin.Model):
        if not model.existFrame(GRASP_FRAME):
            raise ValueError(f"the model has no frame {GRASP_FRAME}: build it with model.with_grasp")
        self._chain = nao_coop_native.Chain(model.saveToString(), FRAME_10, GRASP_FRAME, LENGTH_SCALE, SINGULAR_SIGMA)
        super().__init__(model, self._chain.closure)

    @property
    def native(self):
        """The compiled chain (for tests and benchmarks)."""
        return self._chain

    # ------------------------------------------------------------------ CLIDM and control
    def inverse(
        self,
        q: np.ndarray,
        qd: np.ndarray,
        qdd: np.ndarray,
        scheme: Scheme,
        friction: PassiveFriction | None = None,
        near_singular_sigma: float = NEAR_SINGULAR_SIGMA,
    ) -> ClidmResult:
        """CLIDM (eq. 44-47) at a closed state of all 10 joints, as ClosedLoopDynamics.inverse."""
        friction = friction or PassiveFriction()
        out = self._chain.clidm(q, qd, qdd, scheme.actuated, friction.viscous, friction.coulomb, near_singular_sigma)
        return ClidmResult(tau=out.tau, status=DYNAMICS_STATUS[out.status], min_sigma=out.sigma, gamma_tree=out.gamma)

    def inverse_path(
        self,
        q: np.ndarray,
        qd: np.ndarray,
        qdd: np.ndarray,
        scheme: Scheme,
        friction: PassiveFriction | None = None,
        near_singular_sigma: float = NEAR_SINGULAR_SIGMA,
    ) -> tuple[np.ndarray, tuple[DynamicsStatus, ...], np.ndarray]:
        """The CLIDM at every sample of a path in one call.

        Args:
            q, qd, qdd: (samples, 10) closed states.
            scheme: the actuation scheme.

        Returns:
            (tau (samples, 10), the status of each sample, sigma of each sample).
        """
        friction = friction or PassiveFriction()
        out = self._chain.clidm_path(
            q, qd, qdd, scheme.actuated, friction.viscous, friction.coulomb, near_singular_sigma
        )
        return out.tau, tuple(DYNAMICS_STATUS[code] for code in out.status), out.sigma

    def control_cycle(
        self,
        q: np.ndarray,
        qd: np.ndarray,
        q_ref: np.ndarray,
        qd_ref: np.ndarray,
        qdd_ref: np.ndarray,
        scheme: Scheme,
        kp: float,
        kd: float,
        peak: np.ndarray,
        near_singular_sigma: float = NEAR_SINGULAR_SIGMA,
        gamma_extra: np.ndarray | None = None,
    ) -> ControlCycle:
        """The controller's numerics of one cycle (control.computed_torque) in one call.

        Args:
            q, qd: measured positions and rates (10 each; the dependent rates are replaced by
                those the closure implies).
            q_ref, qd_ref, qdd_ref: the reference (10 each).
            scheme: the actuation scheme.
            kp, kd: gains of qdd_cmd = qdd_ref + kd (qd_ref - qd) + kp (q_ref - q).
            peak: torque limits (10).
            gamma_extra: torques added to the tree's before the projection (10; the joints'
                friction fed forward); None: none.

        Returns:
            A ControlCycle.
        """
        extra = ZERO_TORQUES if gamma_extra is None else gamma_extra
        out = self._chain.control_cycle(
            q, qd, q_ref, qd_ref, qdd_ref, scheme.actuated, float(kp), float(kd), peak, near_singular_sigma, extra
        )
        return ControlCycle(
            tau=out.tau,
            saturated=out.saturated,
            tracking_error=out.tracking_error,
            status=DYNAMICS_STATUS[out.status],
            sigma=out.sigma,
        )

    # ------------------------------------------------------------------ the study
    def evaluate_path(
        self,
        q_start: np.ndarray,
        q_end: np.ndarray,
        scheme: Scheme,
        t_final: float,
        samples: int,
        lower: np.ndarray,
        upper: np.ndarray,
        peak: np.ndarray,
        nominal: np.ndarray,
        speed: np.ndarray,
        friction: PassiveFriction | None = None,
        near_singular_sigma: float = 1e-3,
        branch_jump: float = 0.2,
        keep_samples: bool = False,
        keep_redundant: bool = False,
        with_internal: bool = False,
        grasped: GraspedObject | None = None,
    ) -> PathOutcome:
        """One path of the study: closure at every sample, rates, CLIDM, eta and the limits.

        Args:
            q_start, q_end: the two closed end configurations (10 each).
            scheme: the scheme whose actuated joints follow the quintic between them.
            t_final, samples: duration (s) and number of samples (>= 3).
            lower, upper, peak, nominal, speed: joint ranges and motor limits (10 each).
            keep_redundant: also what :meth:`redundant_path_arrays` gives (with the internal
                model when ``with_internal``, of the object ``grasped``), from the same
                per-sample work instead of a second pass.

        Returns:
            A PathOutcome.
        """
        friction = friction or PassiveFriction()
        out = self._chain.evaluate_path(
            q_start,
            q_end,
            scheme.actuated,
            float(t_final),
            int(samples),
            friction.viscous,
            friction.coulomb,
            near_singular_sigma,
            branch_jump,
            lower,
            upper,
            peak,
            nominal,
            speed,
            keep_samples,
            keep_redundant,
            with_internal,
            _inertia(grasped),
        )
        q = out.q if keep_samples else None
        kept = None if q is None else {"q": q, "qd": out.qd, "qdd": out.qdd, "tau": out.tau}
        redundant = None
        if keep_redundant:
            arrays = out.redundant
            basis = arrays.basis
            if len(basis):
                redundant = _shaped(basis, arrays.offset, arrays.left_map)
        return PathOutcome(
            status=PATH_STATUS[out.status],
            failed_sample=out.failed_sample,
            jump=out.jump,
            end_on_other_branch=out.end_on_other_branch,
            near_singular=out.near_singular,
            out_of_range=out.out_of_range,
            min_sigma=out.min_sigma,
            eta=out.eta,
            peak_exceeded=out.peak_exceeded,
            nominal_exceeded=out.nominal_exceeded,
            speed_exceeded=out.speed_exceeded,
            max_torque_ratio=out.max_torque_ratio,
            samples=kept,
            redundant=redundant,
        )

    # ------------------------------------------------------------------ redundant actuation
    def redundant_path_arrays(
        self,
        scheme: Scheme,
        q: np.ndarray,
        qd: np.ndarray,
        qdd: np.ndarray,
        grasped: GraspedObject | None,
        with_internal: bool,
    ) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None]:
        """At every sample of a minimal scheme's regular path, what the k-motor sets containing
        it need (reference: ``redundant_study.path_arrays_reference``).

        Args:
            scheme: the minimal scheme (its W at every sample must exist).
            q, qd, qdd: the path's states, (samples, 10) each.
            grasped: the object the model's link 5 carries (None: massless).
            with_internal: also the internal wrench model.

        Returns:
            (basis (samples, 10, 4): N = [I; W] in the scheme's coordinates; offset (samples, 6)
            and left_map (samples, 6, 10) with w_int = offset - left_map S_A^T tau_A, object
            frame (:func:`internal_wrench.internal_wrench_map`), or None and None.)
        """
        arrays = self._chain.redundant_path_arrays(q, qd, qdd, scheme.actuated, with_internal, _inertia(grasped))
        return _shaped(arrays.basis, arrays.offset, arrays.left_map)

    # ------------------------------------------------------------------ direct dynamics
    def accelerations(
        self,
        q: np.ndarray,
        qd: np.ndarray,
        tau: np.ndarray,
        passive: np.ndarray | None = None,
        friction: PassiveFriction | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """KKT direct dynamics (direct.ClosedChainDynamics.accelerations).

        Returns:
            (qdd, lambda): the 10 accelerations and the constraint wrench on frame 10 (world axes).
        """
        friction = friction or PassiveFriction()
        passive = np.zeros(10, bool) if passive is None else np.asarray(passive, bool)
        out = self._chain.kkt(q, qd, tau, passive.tolist(), friction.viscous, friction.coulomb)
        return out.qdd, out.constraint_force

    def accelerations_path(
        self,
        q: np.ndarray,
        qd: np.ndarray,
        tau: np.ndarray,
        passive: np.ndarray | None = None,
        friction: PassiveFriction | None = None,
    ) -> np.ndarray:
        """The direct dynamics at many states in one call (the KKT of :meth:`accelerations`).

        Args:
            q, qd, tau: (states, 10) each.
            passive: which joints the friction acts on (10 booleans).

        Returns:
            qdd, (states, 10).
        """
        friction = friction or PassiveFriction()
        passive = np.zeros(10, bool) if passive is None else np.asarray(passive, bool)
        return self._chain.accelerations_path(q, qd, tau, passive.tolist(), friction.viscous, friction.coulomb)

    def project(
        self, q: np.ndarray, qd: np.ndarray, tol: float = 1e-13, max_iterations: int = 10
    ) -> tuple[np.ndarray, np.ndarray, float]:
        """Closest closed state (direct.ClosedChainDynamics.project): (q, qd, closure residual)."""
        out = self._chain.project(q, qd, tol, max_iterations)
        return out.q, out.qd, out.residual

    def step(
        self,
        q: np.ndarray,
        qd: np.ndarray,
        tau: np.ndarray,
        dt: float,
        passive: np.ndarray | None = None,
        friction: PassiveFriction | None = None,
        steps: int = 1,
    ) -> tuple[np.ndarray, np.ndarray, float]:
        """``steps`` RK4 steps of length dt under constant tau, each projected (the sim driver's cycle).

        Returns:
            (q, qd, closure residual after the last projection).
        """
        friction = friction or PassiveFriction()
        passive = np.zeros(10, bool) if passive is None else np.asarray(passive, bool)
        out = self._chain.step(q, qd, tau, float(dt), passive.tolist(), friction.viscous, friction.coulomb, int(steps))
        return out.q, out.qd, out.residual
