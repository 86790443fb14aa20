"""Random trajectories of any described pair and their evaluation under a scheme: the study's
per-scheme paths (study/trajectory.py's, for N joints and mobility m).

A case: a configuration q_start uniform within the limits, a random box (mass and sides from
the description's ``study`` draws, a random orientation, its centre midway between the tips)
held there, and a second closed configuration q_end: a random admissible scheme's actuated
joints moved by up to ``end_spread``, the others by closure (continuation in small steps),
within the limits. Under scheme A the actuated joints follow the quintic between their values
at the two ends; the others follow by closure at every sample (warm-started from the last);
the torques are the pair's CLIDM (model/pair_dynamics.py) and eta = integral of tau^T tau.

A path's status: "ok"; "closure_failure" (a sample that cannot be solved, or singular);
"branch_jump" (a sample-to-sample jump above ``BRANCH_JUMP``, or an end that is not q_end).
"out_of_range" is a flag: a sample outside the joint limits.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from nao_coop_dynamics.model.objects import box_inertia, random_rotation
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_dynamics.model.power import power_loss
from nao_coop_kinematics.closure.pair_closure import PairClosure, PairClosureStatus
from nao_coop_kinematics.model.arm_pair import ArmPair
from nao_coop_kinematics.model.robot_description import StudyDraws
from nao_coop_kinematics.planning.reference import quintic

BRANCH_JUMP = 0.2  # [rad] a larger step of a dependent joint between samples is another branch
END_TOL = 1e-6  # [rad] the path's end against q_end
RANGE_TOL = 1e-9  # [rad] out of range by more than rounding (an end may sit on a limit: pair_case clips)
CONTINUATION_STEPS = 20


@dataclass(frozen=True)
class PairCase:
    """One random object and its two end configurations (description order)."""

    q_start: np.ndarray
    q_end: np.ndarray
    mass: float
    sides: np.ndarray
    placement: pin.SE3  # the box's frame in the first tip's joint frame
    end_scheme: tuple[int, ...]
    model: pin.Model = field(repr=False)  # the arms with the box, closed at q_start


@dataclass(frozen=True)
class PairPath:
    """A path under one scheme: the samples and eta [N^2 m^2 s] (NaN unless ok)."""

    actuated: tuple[int, ...]
    status: str
    eta: float
    flags: frozenset[str]
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray


def _box(pair: ArmPair, q: np.ndarray, draws: StudyDraws, rng: np.random.Generator):
    mass = rng.uniform(*draws.object_mass)
    sides = rng.uniform(*draws.object_size, size=3)
    model, data = pair.bare, pair.bare.createData()
    pin.framesForwardKinematics(model, data, pair.to_pinocchio(q))
    joint = model.frames[pair.tip_frames[0]].parentJoint
    middle = 0.5 * (data.oMf[pair.tip_frames[0]].translation + data.oMf[pair.tip_frames[1]].translation)
    placement = data.oMi[joint].actInv(pin.SE3(random_rotation(rng), middle))
    inertia = pin.Inertia(mass, np.zeros(3), box_inertia(mass, sides))
    return mass, sides, placement, inertia


def continue_closure(closure: PairClosure, actuated, q_from: np.ndarray, target: np.ndarray) -> np.ndarray | None:
    """The closed configuration with the actuated joints at ``target``, reached from ``q_from``
    in small steps (each warm-started from the last): None if a step fails."""
    q = q_from
    start = q_from[list(actuated)]
    for k in range(1, CONTINUATION_STEPS + 1):
        result = closure.solve(actuated, start + (target - start) * k / CONTINUATION_STEPS, q)
        if result.status != PairClosureStatus.OK:
            return None
        q = result.q
    return q


def pair_case(
    pair: ArmPair,
    admissible: list[tuple[int, ...]],
    draws: StudyDraws,
    rng: np.random.Generator,
    attempts: int = 50,
) -> PairCase:
    """Draw a case (module docstring); retries until the second configuration is found within range."""
    for _ in range(attempts):
        q_start = rng.uniform(pair.lower, pair.upper)
        mass, sides, placement, inertia = _box(pair, q_start, draws, rng)
        model = pair.with_grasp(q_start, (inertia, placement))
        closure = PairClosure(pair, model)
        end_scheme = admissible[rng.integers(len(admissible))]
        rows = list(end_scheme)
        target = q_start[rows] + rng.uniform(-draws.end_spread, draws.end_spread, len(rows))
        target = np.clip(target, pair.lower[rows], pair.upper[rows])
        q_end = continue_closure(closure, end_scheme, q_start, target)
        if q_end is not None and np.all(q_end >= pair.lower) and np.all(q_end <= pair.upper):
            return PairCase(q_start, q_end, mass, sides, placement, end_scheme, model)
    raise RuntimeError(f"{pair.name}: no regular second configuration found in {attempts} objects")


def evaluate(
    pair: ArmPair,
    case: PairCase,
    actuated: tuple[int, ...],
    t_final: float,
    samples: int,
    motors: tuple[int, ...] | None = None,
    weights: np.ndarray | None = None,
) -> PairPath:
    """The path of ``case`` under scheme ``actuated`` (module docstring); the torques are those
    of ``motors`` when given (a redundant set containing ``actuated``: least power); eta weighs
    each joint's tau^2 by ``weights`` when given (model/eta_weights.py)."""
    rows = list(actuated)
    closure, dynamics = PairClosure(pair, case.model), PairDynamics(pair, case.model)
    t = np.linspace(0.0, t_final, samples)
    r, rd, rdd = quintic(t, t_final)
    delta = case.q_end[rows] - case.q_start[rows]
    q_all, qd_all, qdd_all, tau_all = (np.full((samples, pair.n), np.nan) for _ in range(4))
    flags: set[str] = set()
    q, status = case.q_start, "ok"
    for k in range(samples):
        solved = closure.solve(actuated, case.q_start[rows] + r[k] * delta, q)
        if solved.status != PairClosureStatus.OK:
            status = "closure_failure"
            break
        if np.abs(solved.q - q).max() > BRANCH_JUMP:
            status = "branch_jump"
            break
        q = solved.q
        qd = closure.rates(q, rd[k] * delta, actuated)
        qdd = closure.accelerations(q, qd, rdd[k] * delta, actuated)
        try:
            result = dynamics.inverse(q, qd, qdd, motors or actuated, len(actuated))
        except ValueError:  # J_c's rank is not N - m here: a special configuration
            status = "closure_failure"
            break
        if not np.isfinite(result.tau).all():
            status = "closure_failure"
            break
        if np.any(q < pair.lower - RANGE_TOL) or np.any(q > pair.upper + RANGE_TOL):
            flags.add("out_of_range")
        q_all[k], qd_all[k], qdd_all[k], tau_all[k] = q, qd, qdd, result.tau
    if status == "ok" and np.abs(q - case.q_end).max() > END_TOL:
        status = "branch_jump"
    scale = 1.0 if weights is None else np.sqrt(weights)
    eta = power_loss(t, tau_all * scale) if status == "ok" else float("nan")
    return PairPath(actuated, status, eta, frozenset(flags), t, q_all, qd_all, qdd_all, tau_all)
