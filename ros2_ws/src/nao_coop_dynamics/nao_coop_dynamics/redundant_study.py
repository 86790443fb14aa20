"""The study with k = 5 or 6 motors: what the extra motors buy on the same motion.

Each trajectory is the minimal study's (same seed, same object and end configurations:
:func:`trajectory.random_case`). Every admissible 4-joint scheme S runs its own joint path
once (:class:`trajectory.PathEvaluator`, closure and minimal CLIDM); every admissible
k-joint set R containing S then distributes torques over that same motion. The basis of the
admissible motions on S's path is N = [I; W] in S's coordinates, so N^T Gamma is S's own
torque vector and only the distribution differs (:mod:`torque_distribution`): least power,
within the motors' peak torques, and optionally a squeeze of the object.

Pure computation: the command (:mod:`nao_coop_dynamics.cli.redundant_study`) writes the files.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.actuation import ActuatedSet, all_actuated_sets
from nao_coop_kinematics.closure import ClosedChain
from nao_coop_kinematics.model import build_model
from nao_coop_kinematics.robot_config import RobotConfig
from nao_coop_kinematics.schemes import Scheme, parse_mask

from .internal_wrench import cut_to_left_wrench, internal_wrench_map, object_rotation6, object_wrench, squeeze_wrench
from .kernel import Kernel
from .study import admissible_schemes, trajectory_case
from .study_config import StudyConfig
from .study_jobs import run_jobs
from .torque_distribution import INFEASIBLE, WRENCH_SCALE, InternalModel
from .torque_distribution_kernel import distribute
from .trajectory import PathEvaluator

DEFAULT_SQUEEZE = 2.0  # N, each hand towards the other


@dataclass(frozen=True)
class RedundantStudySettings:
    trajectories: int
    seed: int
    actuated: int  # k, 5 to 10
    samples: int
    t_final: float
    workers: int
    squeeze: float  # N; 0: no squeeze run
    scheduler: str | None = None  # an existing Dask scheduler; None: here (study_jobs)


def containing_sets(minimal: list[Scheme], k: int) -> dict[Scheme, list[ActuatedSet]]:
    """For each admissible 4-joint scheme, the k-joint sets that contain it (all admissible)."""
    sets = all_actuated_sets(k)
    return {s: [r for r in sets if set(s.actuated) <= set(r.actuated)] for s in minimal}


@dataclass(frozen=True)
class PathArrays:
    """What a minimal path gives every set containing its scheme (per sample)."""

    t: np.ndarray  # (n,)
    qd: np.ndarray  # (n, 10)
    tau: np.ndarray  # (n, 10) the minimal scheme's torques
    basis: np.ndarray  # (n, 10, 4): N = [I; W] in the minimal scheme's coordinates
    internal_offset: np.ndarray | None  # (n, 6) for the squeeze: w_int = offset - map tau
    internal_full_map: np.ndarray | None  # (n, 6, 10)


def path_arrays(kernel: Kernel, grasped, scheme: Scheme, t, q, qd, qdd, tau, with_internal: bool) -> PathArrays:
    """Basis (and the internal-wrench model, friction left out) at every sample of a regular
    minimal path (q, qd, qdd, tau: (n, 10) each, as :meth:`PathEvaluator.evaluate` keeps them),
    by the compiled kernel of the grasped model (:meth:`Kernel.redundant_path_arrays`)."""
    basis, offsets, maps = kernel.redundant_path_arrays(scheme, q, qd, qdd, grasped, with_internal)
    return PathArrays(t=t, qd=qd, tau=tau, basis=basis, internal_offset=offsets, internal_full_map=maps)


def path_arrays_reference(
    model: pin.Model, grasped, scheme: Scheme, t, q, qd, qdd, tau, with_internal: bool
) -> PathArrays:
    """:func:`path_arrays` in Python, sample by sample: the reference the kernel is tested against."""
    chain = ClosedChain(model)
    data = model.createData()
    act, dep = list(scheme.actuated), list(scheme.dependent)
    n = len(t)
    basis = np.zeros((n, 10, 4))
    basis[:, act, :] = np.eye(4)
    offsets = np.zeros((n, 6)) if with_internal else None
    maps = np.zeros((n, 6, 10)) if with_internal else None
    for i in range(n):
        constraint = chain.constraint_jacobian(q[i])
        basis[i, dep, :] = -np.linalg.solve(constraint[:, dep], constraint[:, act])
        if with_internal:
            gamma = pin.rnea(model, data, q[i], qd[i], qdd[i])
            net = object_wrench(model, data, grasped, q[i], qd[i], qdd[i])
            left_map = cut_to_left_wrench(constraint, object_rotation6(model, data))
            offsets[i], maps[i] = internal_wrench_map(left_map, gamma, net, list(range(10)))
    return PathArrays(t=t, qd=qd, tau=tau, basis=basis, internal_offset=offsets, internal_full_map=maps)


def distribute_on_path(
    arrays: PathArrays, scheme: Scheme, actuated: ActuatedSet, peak: np.ndarray, friction, target: np.ndarray | None
) -> dict:
    """:func:`distribute_sets_on_path` for one set."""
    return distribute_sets_on_path(arrays, scheme, [actuated], peak, friction, target)[0]


def distribute_sets_on_path(
    arrays: PathArrays,
    scheme: Scheme,
    sets: list[ActuatedSet],
    peak: np.ndarray,
    friction,
    target: np.ndarray | None,
) -> list[dict]:
    """The k-motor distribution of each set (all of the same k) on a minimal scheme's path, in
    one batched call: eta (NaN when some sample cannot be served within the peak torques: the
    path is then over the peak) and eta of the least-norm torques without bounds.

    With friction on the passive joints, the joints R actuates and S does not stop being
    passive: b_R = tau_S + sum over them of N_j^T tau_f,j (:mod:`redundant`).

    Args:
        arrays: the path's :class:`PathArrays` (with the internal model when ``target`` is given).
        scheme: the minimal scheme S whose path it is; every set contains it.
        sets: the k-joint sets R.
        peak: (10,) peak torques (the bounds).
        friction: the passive joints' friction.
        target: the internal wrench wanted (6,), or None.

    Returns:
        One dict per set: eta_free, eta, peak_exceeded, free_peak_exceeded (and missing_max,
        missing_median of the scaled missing internal wrench with a target).
    """
    acts = np.array([r.actuated for r in sets])  # (S, k)
    force = np.broadcast_to(arrays.tau[:, list(scheme.actuated)], (len(sets),) + (len(arrays.t), 4)).copy()
    offset = arrays.internal_offset
    offsets = None if target is None else np.broadcast_to(offset, (len(sets),) + offset.shape).copy()
    if friction.active:
        for i, actuated in enumerate(sets):
            gained = [j for j in actuated.actuated if j not in scheme.actuated]
            force[i] += np.einsum(
                "nij,nj->ni", arrays.basis[:, gained, :].transpose(0, 2, 1), friction.torque(arrays.qd[:, gained])
            )
            if target is not None:  # Gamma - tau_f on R's passive joints
                passive = actuated.passive
                offsets[i] -= np.einsum(
                    "nij,nj->ni", arrays.internal_full_map[:, :, passive], friction.torque(arrays.qd[:, passive])
                )
    n_act = arrays.basis[:, acts, :].transpose(1, 0, 2, 3)  # (S, n, k, 4)
    internal = None
    if target is not None:
        maps = arrays.internal_full_map[:, :, acts].transpose(2, 0, 1, 3)  # (S, n, 6, k)
        internal = InternalModel(offset=offsets, map=maps)
    bound = peak[acts][:, None, :]  # (S, 1, k)
    bounded = distribute(
        n_act,
        force,
        lower=-bound,
        upper=bound,
        internal=internal,
        target=target,
        stop_at_infeasible=True,
        with_sigma=False,
    )
    feasible = ~np.any(bounded.status == INFEASIBLE, axis=1)
    eta_free = np.trapezoid(np.sum(bounded.tau_free**2, axis=-1), arrays.t, axis=-1)
    eta = np.trapezoid(np.sum(bounded.tau**2, axis=-1), arrays.t, axis=-1)
    free_over = np.any(np.abs(bounded.tau_free) > bound, axis=(1, 2))
    out = []
    for i in range(len(sets)):
        row = {
            "eta_free": float(eta_free[i]),
            "eta": float(eta[i]) if feasible[i] else math.nan,
            "peak_exceeded": not feasible[i],
            "free_peak_exceeded": bool(free_over[i]),
        }
        if target is not None:
            scaled_missing = np.linalg.norm(WRENCH_SCALE * bounded.missing[i], axis=1)
            row.update({"missing_max": float(scaled_missing.max()), "missing_median": float(np.median(scaled_missing))})
        out.append(row)
    return out


def squeeze_on_path(
    arrays: PathArrays, scheme: Scheme, sets: list[ActuatedSet], plain: list[dict], peak: np.ndarray, friction, target
) -> list[dict]:
    """The distribution with the squeeze ``target`` for each set, given its distribution without.

    Whether a path can be served within the peaks does not depend on the objective (the same
    equalities N_A^T tau = b and the same bounds), so a set over the peak without the squeeze is
    over it with the squeeze: its torques are the unbounded ones (for the missing internal
    wrench) and its eta NaN, without solving QPs that must fail.
    """
    over = [i for i, row in enumerate(plain) if row["peak_exceeded"]]
    within = [i for i, row in enumerate(plain) if not row["peak_exceeded"]]
    out: list[dict] = [{}] * len(sets)
    if within:
        served = distribute_sets_on_path(arrays, scheme, [sets[i] for i in within], peak, friction, target)
        for i, row in zip(within, served):
            out[i] = row
    if over:
        unbounded = distribute_sets_on_path(
            arrays, scheme, [sets[i] for i in over], np.full(10, np.inf), friction, target
        )
        for i, row in zip(over, unbounded):
            out[i] = {**row, "eta": math.nan, "peak_exceeded": True}
    return out


# the pair fields of a minimal path's own row (every row has the same fields)
_EMPTY_PAIR = {"eta_free": math.nan, "eta": math.nan, "peak_exceeded": False, "free_peak_exceeded": False}
_EMPTY_SQUEEZE = {
    "eta_squeeze": math.nan,
    "squeeze_peak_exceeded": False,
    "squeeze_missing_max": math.nan,
    "squeeze_missing_median": math.nan,
}

# ------------------------------------------------------------------ the workers
_WORKER: dict = {}


def init_worker(config: RobotConfig, study: StudyConfig, admissible_masks: list[str], k: int, squeeze: float) -> None:
    """Per process: the model, the evaluator and the scheme/set pairs."""
    model = build_model(config)
    admissible = [parse_mask(m) for m in admissible_masks]
    _WORKER.update(
        config=config,
        study=study,
        model=model,
        admissible=admissible,
        squeeze=squeeze,
        containing=containing_sets(admissible, k),
        evaluator=PathEvaluator.for_study(model, config, study),
    )


def run_trajectory(args: tuple[int, int, int, float]) -> list[dict]:
    """Rows (trajectory, minimal scheme, k-set) for trajectory ``index``, plus one row per
    minimal scheme with an empty ``mask`` (the minimal path itself)."""
    index, seed, samples, t_final = args
    w = _WORKER
    config, study = w["config"], w["study"]
    case = trajectory_case(w["model"], config, study, w["admissible"], seed, index)  # the minimal study's draw
    evaluator: PathEvaluator = w["evaluator"]
    grasped_model = evaluator.grasped_model(case)
    kernel = Kernel(grasped_model)  # one per trajectory, for all its schemes
    target = squeeze_wrench(grasped_model, w["squeeze"]) if w["squeeze"] else None
    rows = []
    for scheme in w["admissible"]:
        path = evaluator.evaluate(case, scheme, t_final, samples, kernel=kernel, keep_samples=True)
        status = path.status
        if status == "ok" and not np.all(np.isfinite(path.tau)):
            status = "singular_sample"  # W does not exist at a sample: no basis there
        regular = status == "ok"
        base = {
            "trajectory": index,
            "minimal_mask": scheme.mask,
            "status": status,
            "eta_minimal": path.eta,
            "minimal_peak_exceeded": path.peak_exceeded,
            "object_mass": case.grasped.mass,
        }
        rows.append({**base, "mask": "", "added": "", **_EMPTY_PAIR, **(_EMPTY_SQUEEZE if target is not None else {})})
        if not regular:
            continue
        arrays = path_arrays(
            kernel, case.grasped, scheme, path.t, path.q, path.qd, path.qdd, path.tau, target is not None
        )
        sets = w["containing"][scheme]
        plain = distribute_sets_on_path(arrays, scheme, sets, config.peak_torque, study.friction, None)
        squeezed = (
            None
            if target is None
            else squeeze_on_path(arrays, scheme, sets, plain, config.peak_torque, study.friction, target)
        )
        for i, actuated in enumerate(sets):
            row = {
                **base,
                "mask": actuated.mask,
                "added": " ".join(str(j + 1) for j in actuated.actuated if j not in scheme.actuated),
                **plain[i],
            }
            if squeezed is not None:
                row.update(
                    {
                        "eta_squeeze": squeezed[i]["eta"],
                        "squeeze_peak_exceeded": squeezed[i]["peak_exceeded"],
                        "squeeze_missing_max": squeezed[i]["missing_max"],
                        "squeeze_missing_median": squeezed[i]["missing_median"],
                    }
                )
            rows.append(row)
    return rows


def run_redundant_study(
    config: RobotConfig, study: StudyConfig, settings: RedundantStudySettings, progress: bool = False
) -> tuple[list[Scheme], list[dict]]:
    """All rows, ordered by trajectory; the admissible minimal schemes. Runs where
    :func:`study_jobs.run_jobs` says (``workers``, ``scheduler``), with a progress bar if asked."""
    model = build_model(config)
    admissible = admissible_schemes(model, config)
    init_args = (config, study, [s.mask for s in admissible], settings.actuated, settings.squeeze)
    jobs = [(i, settings.seed, settings.samples, settings.t_final) for i in range(settings.trajectories)]
    results = run_jobs(init_worker, init_args, run_trajectory, jobs, settings.workers, settings.scheduler, progress)
    return admissible, [row for rows in results for row in rows]


# ------------------------------------------------------------------ aggregation
def _quartiles(values) -> dict:
    values = np.asarray([v for v in values if np.isfinite(v)], float)
    if not values.size:
        return {"n": 0, "median": math.nan, "q25": math.nan, "q75": math.nan}
    q25, median, q75 = np.percentile(values, [25, 50, 75])
    return {"n": int(values.size), "median": float(median), "q25": float(q25), "q75": float(q75)}


def _helps_most(by_added: dict) -> dict:
    """The added joint(s) with the lowest median pair ratio, and with the largest share of
    the minimal paths over the peak that the k-set serves within it."""
    finite = {a: v for a, v in by_added.items() if np.isfinite(v["pair_ratio"]["median"])}
    served = {a: v["fixed"] / v["minimal_over_peak"] for a, v in by_added.items() if v["minimal_over_peak"]}
    return {
        "eta": min(finite, key=lambda a: finite[a]["pair_ratio"]["median"]) if finite else None,
        "peak": max(served, key=served.get) if served else None,
        "peak_share_served": served,
    }


def summarize(rows: list[dict]) -> dict:
    """The study's answers, from its rows.

    - ``best_vs_best``: per trajectory, the lowest eta of any k-set (on any minimal path,
      within the bounds where feasible) over the lowest eta of any minimal scheme;
    - ``pair_ratio``: eta of the k-set over eta of the minimal scheme, same path;
    - ``violations``: minimal paths over the peak torque, and how many of them every / the
      best containing k-set serves within the peak;
    - ``by_added``: per added joint (joints, for k = 6), the pair ratio and the fixes;
    - ``squeeze``: the relative eta increase of a squeeze, and its missing part.
    """
    minimal = [r for r in rows if r["mask"] == ""]
    pairs = [r for r in rows if r["mask"] != ""]
    best_min: dict[int, float] = {}
    for r in minimal:
        if r["status"] == "ok" and np.isfinite(r["eta_minimal"]):
            best_min[r["trajectory"]] = min(best_min.get(r["trajectory"], math.inf), r["eta_minimal"])
    best_red: dict[int, float] = {}
    for r in pairs:
        if not r["peak_exceeded"]:
            best_red[r["trajectory"]] = min(best_red.get(r["trajectory"], math.inf), r["eta"])
    common = sorted(set(best_min) & set(best_red))
    over = {(r["trajectory"], r["minimal_mask"]) for r in minimal if r["status"] == "ok" and r["minimal_peak_exceeded"]}
    paired = {(r["trajectory"], r["minimal_mask"]) for r in pairs}
    over_regular = over & paired  # linear: a study has some 10^5-10^6 pairs
    fixed_by_some = {
        (r["trajectory"], r["minimal_mask"])
        for r in pairs
        if (r["trajectory"], r["minimal_mask"]) in over and not r["peak_exceeded"]
    }
    over_pairs = [r for r in pairs if r["minimal_peak_exceeded"]]
    by_added = {}
    for added in sorted({r["added"] for r in pairs}, key=lambda a: [int(x) for x in a.split()]):
        mine = [r for r in pairs if r["added"] == added]
        mine_over = [r for r in mine if r["minimal_peak_exceeded"]]
        by_added[added] = {
            "pairs": len(mine),
            "pair_ratio": _quartiles([r["eta"] / r["eta_minimal"] for r in mine if not r["peak_exceeded"]]),
            "minimal_over_peak": len(mine_over),
            "fixed": sum(not r["peak_exceeded"] for r in mine_over),
        }
    summary = {
        "trajectories": len({r["trajectory"] for r in rows}),
        "minimal_paths": len(minimal),
        "minimal_paths_regular": sum(r["status"] == "ok" for r in minimal),
        "pairs": len(pairs),
        "best_vs_best": _quartiles([best_red[t] / best_min[t] for t in common]),
        "best_minimal_eta": _quartiles([best_min[t] for t in common]),
        "best_redundant_eta": _quartiles([best_red[t] for t in common]),
        "pair_ratio": _quartiles([r["eta"] / r["eta_minimal"] for r in pairs if not r["peak_exceeded"]]),
        "pair_ratio_free": _quartiles([r["eta_free"] / r["eta_minimal"] for r in pairs]),
        "violations": {
            "minimal_paths_over_peak": len(over),
            "of_which_regular": len(over_regular),
            "served_by_some_containing_set": len(fixed_by_some),
            "pairs_over_peak": len(over_pairs),
            "pairs_fixed": sum(not r["peak_exceeded"] for r in over_pairs),
            "pairs_over_peak_least_norm": sum(r["free_peak_exceeded"] for r in over_pairs),
            "pairs_newly_over_peak": sum(r["peak_exceeded"] and not r["minimal_peak_exceeded"] for r in pairs),
        },
        "by_added": by_added,
        "helps_most": _helps_most(by_added),
    }
    squeezed = [r for r in pairs if "eta_squeeze" in r and not r["peak_exceeded"] and not r["squeeze_peak_exceeded"]]
    if any("eta_squeeze" in r for r in pairs):
        summary["squeeze"] = {
            "pairs": len(squeezed),
            "relative_eta_increase": _quartiles([r["eta_squeeze"] / r["eta"] - 1.0 for r in squeezed]),
            "absolute_eta_increase": _quartiles([r["eta_squeeze"] - r["eta"] for r in squeezed]),
            "missing_median_N": _quartiles([r["squeeze_missing_median"] for r in squeezed]),
            "pairs_over_peak_with_squeeze": sum(r.get("squeeze_peak_exceeded", False) for r in pairs),
        }
    return summary


def settings_record(settings: RedundantStudySettings, study: StudyConfig) -> dict:
    record = asdict(settings)
    record.update({"study_config": study.source, "passive_friction": asdict(study.friction)})
    return record
