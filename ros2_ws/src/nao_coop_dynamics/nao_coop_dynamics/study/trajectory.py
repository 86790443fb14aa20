"""Random trajectories (Appendix C) and their evaluation under a scheme.

A case: a random object grasped at a random configuration q_start within NAO's ranges,
and a second closed configuration q_end of the same object (the actuated joints of a
randomly chosen admissible scheme moved by up to ``end_spread``, the others by closure,
within the ranges). "The same object and the same trajectory for each actuation scheme"
is taken as: the same object and the same two end configurations; under scheme S the
actuated joints of S follow the quintic r(t) between their values at the two ends and the
other joints follow by closure at every sample.

A path is flagged: "out_of_range" when it leaves NAO's ranges, "near_singular" when J_s,dep
comes close to singular (its torques are large but computed; at an exact singularity they
are infinite). Its status is "closure_failure" when a sample cannot be solved, or
"branch_jump" when it jumps to another closure branch (a sample-to-sample jump above
``branch_jump``, or an end that is not q_end): those have no power loss (NaN).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from nao_coop_dynamics.kernel import Kernel
from nao_coop_dynamics.model.clidm import PassiveFriction, closed_loop_torques
from nao_coop_dynamics.model.objects import random_object
from nao_coop_dynamics.model.path_status import PathStatus
from nao_coop_dynamics.model.power import check_limits, power_loss
from nao_coop_kinematics.closure.closure import SINGULAR_SIGMA, ClosedChain
from nao_coop_kinematics.closure.linalg import solve
from nao_coop_kinematics.closure.sampling import nearby_closed_configuration, random_grasp, within
from nao_coop_kinematics.model.model import GraspedObject, with_grasp
from nao_coop_kinematics.planning.reference import quintic
from nao_coop_kinematics.schemes import Scheme


@dataclass(frozen=True)
class Case:
    """One random object and its two end configurations."""

    index: int
    q_start: np.ndarray
    q_end: np.ndarray
    grasped: GraspedObject
    end_scheme: Scheme  # the scheme used to sample q_end (any admissible one would do)


def random_case(
    model: pin.Model,
    lower: np.ndarray,
    upper: np.ndarray,
    admissible: list[Scheme],
    mass_range: tuple[float, float],
    side_range: tuple[float, float],
    end_spread: float,
    rng: np.random.Generator,
    index: int = 0,
    attempts: int = 50,
) -> Case:
    """Draw a case; retries until the second configuration is regular and within range.

    The continuation to the second configuration runs on the compiled kernel (the same
    solves as ClosedChain.solve_positions, to rounding)."""
    for _ in range(attempts):
        q_start = random_grasp(lower, upper, rng)
        grasped = random_object(model, q_start, mass_range, side_range, rng)
        chain = Kernel(with_grasp(model, q_start, None))  # the compiled solve_positions of ClosedChain
        end_scheme = admissible[rng.integers(len(admissible))]
        end = nearby_closed_configuration(chain, end_scheme, q_start, rng, end_spread, lower, upper, attempts=5)
        if end is not None:
            return Case(index=index, q_start=q_start, q_end=end.q, grasped=grasped, end_scheme=end_scheme)
    raise RuntimeError(f"no regular second configuration found in {attempts} objects")


@dataclass
class PathResult:
    scheme: Scheme
    status: PathStatus
    flags: set[str] = field(default_factory=set)
    t: np.ndarray | None = None
    q: np.ndarray | None = None
    qd: np.ndarray | None = None
    qdd: np.ndarray | None = None
    tau: np.ndarray | None = None
    min_sigma: float = np.nan
    eta: float = np.nan
    peak_exceeded: bool = False
    nominal_exceeded: bool = False
    speed_exceeded: bool = False
    max_torque_ratio: float = np.nan  # max over samples and joints of |tau| / peak
    reason: str = ""
    # with keep_redundant: (basis, offset, left_map) as Kernel.redundant_path_arrays gives them
    redundant: tuple | None = None


class PathEvaluator:
    """Evaluates cases under schemes: closure at every sample, then the CLIDM.

    :meth:`evaluate` runs the compiled kernel (``Kernel.evaluate_path``, one call per
    path). :meth:`evaluate_reference` is the same computation in Python, the readable
    reference the kernel is tested against: per sample, one closure solve warm-started by a
    second-order predictor, two linear solves on J_s,dep, one RNEA and the CLIDM step
    shared with :class:`ClosedLoopDynamics` (clidm.closed_loop_torques).
    """

    @classmethod
    def for_study(cls, model: pin.Model, config, study) -> PathEvaluator:
        """The evaluator of the study's settings: the robot's ranges and motor limits, the study's
        friction and thresholds (a RobotConfig and a StudyConfig)."""
        return cls(
            model,
            config.lower_mdh,
            config.upper_mdh,
            config.peak_torque,
            config.nominal_torque,
            config.speed_limit,
            friction=study.friction,
            near_singular_sigma=study.near_singular_sigma,
            branch_jump=study.branch_jump,
        )

    def __init__(
        self,
        model: pin.Model,
        lower: np.ndarray,
        upper: np.ndarray,
        peak: np.ndarray,
        nominal: np.ndarray,
        speed: np.ndarray,
        friction: PassiveFriction | None = None,
        near_singular_sigma: float = 1e-3,
        branch_jump: float = 0.2,
    ):
        self.base_model = model
        self.lower, self.upper = lower, upper
        self.peak, self.nominal, self.speed = peak, nominal, speed
        self.friction = friction or PassiveFriction()
        self.near_singular_sigma = near_singular_sigma
        self.branch_jump = branch_jump

    def grasped_model(self, case: Case) -> pin.Model:
        return with_grasp(self.base_model, case.q_start, case.grasped)

    def kernel(self, case: Case) -> Kernel:
        """The compiled chain of the case's grasped model (build it once for all schemes)."""
        return Kernel(self.grasped_model(case))

    def evaluate(
        self,
        case: Case,
        scheme: Scheme,
        t_final: float,
        samples: int,
        model: pin.Model | None = None,
        keep_samples: bool = False,
        kernel: Kernel | None = None,
        keep_redundant: bool = False,
        with_internal: bool = False,
    ) -> PathResult:
        """The path of ``case`` under ``scheme``, by the compiled kernel.

        Args:
            case: the object and its two end configurations.
            scheme: the scheme whose actuated joints follow the quintic.
            t_final, samples: duration (s) and number of samples.
            model: the grasped model (used only when ``kernel`` is None; built when both are).
            keep_samples: keep t, q, qd, qdd, tau in the result.
            kernel: ``self.kernel(case)``: build it once per case for all its schemes.
            keep_redundant, with_internal: also the redundant study's arrays of a regular path
                (``redundant``; with the internal model of the case's object), in the same pass.

        Returns:
            A PathResult.
        """
        if kernel is None:
            kernel = Kernel(model) if model is not None else self.kernel(case)
        out = kernel.evaluate_path(
            case.q_start,
            case.q_end,
            scheme,
            t_final,
            samples,
            self.lower,
            self.upper,
            self.peak,
            self.nominal,
            self.speed,
            friction=self.friction,
            near_singular_sigma=self.near_singular_sigma,
            branch_jump=self.branch_jump,
            keep_samples=keep_samples,
            keep_redundant=keep_redundant,
            with_internal=with_internal,
            grasped=case.grasped,
        )
        result = PathResult(scheme=scheme, status=out.status)
        if out.near_singular:
            result.flags.add("near_singular")
        if out.out_of_range:
            result.flags.add("out_of_range")
        t = np.linspace(0.0, t_final, samples)
        if out.status == "closure_failure":
            result.reason = f"no closure at t = {t[out.failed_sample]:.3f} s"
            return result
        if out.status == "branch_jump":
            result.reason = (
                "the path ends on another closure branch than q_end"
                if out.end_on_other_branch
                else f"jump of {out.jump:.2f} rad at t = {t[out.failed_sample]:.3f} s"
            )
            return result
        result.min_sigma, result.eta = out.min_sigma, out.eta
        result.peak_exceeded, result.nominal_exceeded = out.peak_exceeded, out.nominal_exceeded
        result.speed_exceeded, result.max_torque_ratio = out.speed_exceeded, out.max_torque_ratio
        if keep_samples and out.samples is not None:
            result.t = t
            result.q, result.qd, result.qdd, result.tau = (out.samples[k] for k in ("q", "qd", "qdd", "tau"))
        result.redundant = out.redundant
        return result

    def evaluate_reference(
        self,
        case: Case,
        scheme: Scheme,
        t_final: float,
        samples: int,
        model: pin.Model | None = None,
        keep_samples: bool = False,
    ) -> PathResult:
        """:meth:`evaluate` in Python: the reference (``model``: the grasped model, built when None)."""
        model = model if model is not None else self.grasped_model(case)
        chain = ClosedChain(model)
        data = model.createData()
        act, dep = scheme.actuated, scheme.dependent
        t = np.linspace(0.0, t_final, samples)
        r, rd, rdd = quintic(t, t_final)
        delta = case.q_end[act] - case.q_start[act]
        q_act, qd_act, qdd_act = (case.q_start[act] + r[:, None] * delta, rd[:, None] * delta, rdd[:, None] * delta)
        q_all, qd_all, qdd_all = (np.zeros((samples, 10)) for _ in range(3))
        tau = np.zeros((samples, 10))
        result = PathResult(scheme=scheme, status=PathStatus.OK)
        min_sigma = np.inf
        q, qd, qdd = case.q_start.copy(), np.zeros(10), np.zeros(10)
        dt = t[1] - t[0]
        for k in range(samples):
            warm = q + qd * dt + 0.5 * qdd * dt * dt if k else q
            solved = chain.solve_positions(scheme, q_act[k], warm)
            if solved.status == "unreachable":
                result.status, result.reason = PathStatus.CLOSURE_FAILURE, f"no closure at t = {t[k]:.3f} s"
                return result
            if k and np.abs(solved.q - q).max() > self.branch_jump:
                result.status, result.reason = (
                    PathStatus.BRANCH_JUMP,
                    f"jump of {np.abs(solved.q - q).max():.2f} rad at t = {t[k]:.3f} s",
                )
                return result
            q = solved.q
            min_sigma = min(min_sigma, solved.min_sigma)
            if solved.min_sigma < SINGULAR_SIGMA:
                # W does not exist here: the torque is unbounded; go on with a plain predictor
                result.flags.add("near_singular")
                tau[k, act] = np.inf
                q_all[k] = q
                qd, qdd = np.zeros(10), np.zeros(10)
                continue
            # the workspace of chain holds q: J_s there
            constraint = chain.constraint_jacobian_at_current()
            j_dep = constraint[:, dep]
            w = -solve(j_dep, constraint[:, act])
            qd = np.empty(10)
            qd[act], qd[dep] = qd_act[k], w @ qd_act[k]
            drift = chain.drift(q, qd)
            qdd = np.empty(10)
            qdd[act] = qdd_act[k]
            qdd[dep] = w @ qdd_act[k] - solve(j_dep, drift)
            gamma = pin.rnea(model, data, q, qd, qdd)
            tau[k] = closed_loop_torques(gamma, w, scheme, qd, self.friction)
            q_all[k], qd_all[k], qdd_all[k] = q, qd, qdd
        if np.abs(q - case.q_end).max() > 1e-6:
            result.status, result.reason = PathStatus.BRANCH_JUMP, "the path ends on another closure branch than q_end"
            return result
        if min_sigma < self.near_singular_sigma:
            result.flags.add("near_singular")
        if not all(within(q_k, self.lower, self.upper) for q_k in q_all):
            result.flags.add("out_of_range")
        result.min_sigma = float(min_sigma)
        with np.errstate(invalid="ignore", over="ignore"):
            result.eta = power_loss(t, tau)
        limits = check_limits(tau, qd_all, self.peak, self.nominal, self.speed)
        result.peak_exceeded, result.nominal_exceeded = limits.any_peak, limits.any_nominal
        result.speed_exceeded = limits.any_speed
        result.max_torque_ratio = float(np.max(np.abs(tau[:, act]) / self.peak[act]))
        if keep_samples:
            result.t, result.q, result.qd, result.qdd, result.tau = t, q_all, qd_all, qdd_all, tau
        return result
