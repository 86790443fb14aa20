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

from nao_coop_dynamics.distribution.torque_distribution import INFEASIBLE, WRENCH_SCALE
from nao_coop_dynamics.distribution.torque_distribution_kernel import distribute_on_paths
from nao_coop_dynamics.kernel import Kernel
from nao_coop_dynamics.model.internal_wrench import (
    cut_to_left_wrench,
    internal_wrench_map,
    object_rotation6,
    object_wrench,
    squeeze_wrench,
)
from nao_coop_dynamics.study.study import admissible_schemes, trajectory_case
from nao_coop_dynamics.study.study_config import StudyConfig
from nao_coop_dynamics.study.study_jobs import run_jobs
from nao_coop_dynamics.study.trajectory import PathEvaluator
from nao_coop_kinematics.actuation import ActuatedSet, all_actuated_sets
from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.model.robot_config import RobotConfig
from nao_coop_kinematics.schemes import Scheme, parse_mask

DEFAULT_SQUEEZE = 2.0  # N, each hand towards the other
PAIRS_PER_CALL = 60  # (path, set) pairs per batched distribution: bounds its arrays (some 10 MB)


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
    by the compiled kernel of the grasped model in a pass of its own
    (:meth:`Kernel.redundant_path_arrays`). The study takes the same arrays from the path's own
    pass (``evaluate(keep_redundant=True)``); this one is what that pass and the reference are
    tested against."""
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


@dataclass(frozen=True)
class PathSets:
    """A regular minimal path and the k-joint sets that distribute torques on it."""

    arrays: PathArrays
    scheme: Scheme  # the minimal scheme S whose path it is
    sets: list[ActuatedSet]  # the sets R, all of the same k, each containing S


@dataclass(frozen=True)
class PairBatch:
    """Every (path, set) pair of L paths, as the distribution takes them (P pairs, n samples):
    each pair reads N_A and E from its path's arrays of all 10 joints (no copy per set)."""

    basis: np.ndarray  # (L, n, 10, 4) N = [I; W] of each path
    map: np.ndarray | None  # (L, n, 6, 10) the internal wrench's map of each path, when built
    path_of: np.ndarray  # (P,) each pair's path
    acts: np.ndarray  # (P, k) each pair's actuated joints
    force: np.ndarray  # (P, n, 4) b = N^T Gamma (with friction: of the set's passive joints)
    offset: np.ndarray | None  # (P, n, 6) the internal wrench's offset, when built
    t: np.ndarray  # (P, n)
    sets_per_path: list[int]


def pair_batch(paths: list[PathSets], friction, with_internal: bool) -> PairBatch:
    """The pairs of ``paths`` (the same number of samples each; with the internal model when
    ``with_internal``).

    With friction on the passive joints, the joints R actuates and S does not stop being
    passive: b_R = tau_S + sum over them of N_j^T tau_f,j (:mod:`redundant`), and the internal
    wrench's offset holds Gamma - tau_f on R's passive joints.
    """
    counts = [len(p.sets) for p in paths]
    path_of = np.repeat(np.arange(len(paths)), counts)
    acts = np.array([r.actuated for p in paths for r in p.sets])  # (P, k)
    force = np.concatenate(
        [
            np.broadcast_to(p.arrays.tau[:, list(p.scheme.actuated)], (len(p.sets),) + p.arrays.tau.shape[:1] + (4,))
            for p in paths
        ]
    )
    t = np.stack([p.arrays.t for p in paths])[path_of]
    offset = np.stack([p.arrays.internal_offset for p in paths])[path_of] if with_internal else None
    if friction.active:
        first = 0
        for path, size in zip(paths, counts):
            a, pairs = path.arrays, slice(first, first + size)
            tau_f = friction.torque(a.qd)  # (n, 10)
            gained = np.array([[j for j in r.actuated if j not in path.scheme.actuated] for r in path.sets])
            force[pairs] += np.einsum("nsgc,nsg->snc", a.basis[:, gained, :], tau_f[:, gained])
            if with_internal:
                passive = np.array([r.passive for r in path.sets])
                offset[pairs] -= np.einsum("nhsj,nsj->snh", a.internal_full_map[:, :, passive], tau_f[:, passive])
            first += size
    return PairBatch(
        basis=np.stack([p.arrays.basis for p in paths]),
        map=np.stack([p.arrays.internal_full_map for p in paths]) if with_internal else None,
        path_of=path_of,
        acts=acts,
        force=force,
        offset=offset,
        t=t,
        sets_per_path=counts,
    )


def distribute_on_path(
    arrays: PathArrays, scheme: Scheme, actuated: ActuatedSet, peak: np.ndarray, friction, target: np.ndarray | None
) -> dict:
    """:func:`distribute_pairs` for one set on one path."""
    return distribute_sets_on_path(arrays, scheme, [actuated], peak, friction, target)[0]


def distribute_sets_on_path(
    arrays: PathArrays,
    scheme: Scheme,
    sets: list[ActuatedSet],
    peak: np.ndarray,
    friction,
    target: np.ndarray | None,
) -> list[dict]:
    """:func:`distribute_pairs` for the sets of one path."""
    batch = pair_batch([PathSets(arrays, scheme, sets)], friction, target is not None)
    return distribute_pairs(batch, peak, target)[0]


def distribute_pairs(
    batch: PairBatch, peak: np.ndarray, target: np.ndarray | None = None, unbounded: np.ndarray | None = None
) -> list[list[dict]]:
    """The k-motor distribution of every (path, set) pair, in one batched call: eta (NaN when
    some sample cannot be served within the peak torques: the path is then over the peak)
    and eta of the least-norm torques without bounds.

    Args:
        batch: the pairs (:func:`pair_batch`; with the internal model when ``target`` is given).
        peak: (10,) peak torques (the bounds).
        target: the internal wrench wanted (6,), or None.
        unbounded: (P,) bool: the pairs distributed without bounds (their eta is then that of
            the unbounded torques).

    Returns:
        Per path, one dict per set: eta_free, eta, peak_exceeded, free_peak_exceeded (and
        missing_max, missing_median of the scaled missing internal wrench with a target).
    """
    bound = np.array(peak, float)[batch.acts][:, None, :]  # (P, 1, k)
    if unbounded is not None:
        bound[np.asarray(unbounded, bool)] = np.inf
    bounded = distribute_on_paths(
        batch.basis,
        batch.acts,
        batch.path_of,
        batch.force,
        lower=-bound,
        upper=bound,
        offset=None if target is None else batch.offset,
        paths_map=None if target is None else batch.map,
        target=target,
        stop_at_infeasible=True,
        with_sigma=False,
    )
    feasible = ~np.any(bounded.status == INFEASIBLE, axis=1)
    eta_free = np.trapezoid(np.sum(bounded.tau_free**2, axis=-1), batch.t, axis=-1)
    eta = np.trapezoid(np.sum(bounded.tau**2, axis=-1), batch.t, axis=-1)
    free_over = np.any(np.abs(bounded.tau_free) > bound, axis=(1, 2))
    if target is not None:
        scaled_missing = np.linalg.norm(WRENCH_SCALE * bounded.missing, axis=-1)  # (P, n)
        missing_max, missing_median = scaled_missing.max(axis=1), np.median(scaled_missing, axis=1)
    rows = []
    for i in range(len(batch.acts)):
        row = {
            "eta_free": float(eta_free[i]),
            "eta": float(eta[i]) if feasible[i] else math.nan,
            "peak_exceeded": not feasible[i],
            "free_peak_exceeded": bool(free_over[i]),
        }
        if target is not None:
            row.update({"missing_max": float(missing_max[i]), "missing_median": float(missing_median[i])})
        rows.append(row)
    starts = np.cumsum([0] + batch.sets_per_path)
    return [rows[a:b] for a, b in zip(starts[:-1], starts[1:])]


def squeeze_on_path(
    arrays: PathArrays, scheme: Scheme, sets: list[ActuatedSet], plain: list[dict], peak: np.ndarray, friction, target
) -> list[dict]:
    """:func:`squeeze_pairs` for the sets of one path."""
    return squeeze_pairs(pair_batch([PathSets(arrays, scheme, sets)], friction, True), [plain], peak, target)[0]


def squeeze_pairs(batch: PairBatch, plain: list[list[dict]], peak: np.ndarray, target: np.ndarray) -> list[list[dict]]:
    """The distribution with the squeeze ``target`` of every pair, given its distribution without
    (``plain``, as :func:`distribute_pairs` returns it; ``batch`` with the internal model).

    Whether a path can be served within the peaks does not depend on the objective (the same
    equalities N_A^T tau = b and the same bounds), so a set over the peak without the squeeze is
    over it with the squeeze: its torques are the unbounded ones (for the missing internal
    wrench) and its eta NaN, without solving QPs that must fail.
    """
    over = np.array([row["peak_exceeded"] for rows in plain for row in rows], bool)
    squeezed = distribute_pairs(batch, peak, target, unbounded=over)
    return [
        [
            {**row, "eta": math.nan, "peak_exceeded": True} if before["peak_exceeded"] else row
            for row, before in zip(rows, old)
        ]
        for rows, old in zip(squeezed, plain)
    ]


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
        containing=(containing := containing_sets(admissible, k)),
        labels={  # per scheme, each set's (mask, added joints), as the rows write them
            s: [(r.mask, " ".join(str(j + 1) for j in r.actuated if j not in s.actuated)) for r in sets]
            for s, sets in containing.items()
        },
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
    groups, paths, path_rows = [], [], []  # groups: per scheme, its minimal row, then its pairs
    for scheme in w["admissible"]:
        path = evaluator.evaluate(
            case,
            scheme,
            t_final,
            samples,
            kernel=kernel,
            keep_samples=True,
            keep_redundant=True,
            with_internal=target is not None,
        )
        status = path.status
        if status == "ok" and not np.all(np.isfinite(path.tau)):
            status = "singular_sample"  # W does not exist at a sample: no basis there
        base = {
            "trajectory": index,
            "minimal_mask": scheme.mask,
            "status": status,
            "eta_minimal": path.eta,
            "minimal_peak_exceeded": path.peak_exceeded,
            "object_mass": case.grasped.mass,
        }
        groups.append(
            [{**base, "mask": "", "added": "", **_EMPTY_PAIR, **(_EMPTY_SQUEEZE if target is not None else {})}]
        )
        if status != "ok":
            continue
        basis, offsets, maps = path.redundant  # path_arrays, from the path's own pass
        arrays = PathArrays(
            t=path.t, qd=path.qd, tau=path.tau, basis=basis, internal_offset=offsets, internal_full_map=maps
        )
        paths.append(PathSets(arrays, scheme, w["containing"][scheme]))
        path_rows.append((base, groups[-1]))  # per path: its rows' common fields, its group
    # a few batched calls per trajectory, a bounded number of pairs each (memory)
    per_call = max(1, PAIRS_PER_CALL // max(len(p.sets) for p in paths)) if paths else 1
    for first in range(0, len(paths), per_call):
        chunk = paths[first : first + per_call]
        batch = pair_batch(chunk, study.friction, target is not None)
        plain = distribute_pairs(batch, config.peak_torque)
        squeezed = None if target is None else squeeze_pairs(batch, plain, config.peak_torque, target)
        for c, path_sets in enumerate(chunk):
            scheme, (base, group) = path_sets.scheme, path_rows[first + c]
            for i, (mask, added) in enumerate(w["labels"][scheme]):
                row = {**base, "mask": mask, "added": added, **plain[c][i]}
                if squeezed is not None:
                    sq = squeezed[c][i]
                    row.update(
                        {
                            "eta_squeeze": sq["eta"],
                            "squeeze_peak_exceeded": sq["peak_exceeded"],
                            "squeeze_missing_max": sq["missing_max"],
                            "squeeze_missing_median": sq["missing_median"],
                        }
                    )
                group.append(row)
    return [row for group in groups for row in group]


def run_redundant_study(
    config: RobotConfig,
    study: StudyConfig,
    settings: RedundantStudySettings,
    progress: bool = False,
    on_plan=None,
    store=None,
) -> tuple[list[Scheme], list[dict]]:
    """All rows, ordered by trajectory; the admissible minimal schemes. Runs where
    :func:`study_jobs.run_jobs` says (``workers``, ``scheduler``), with a progress bar if asked."""
    model = build_model(config)
    admissible = admissible_schemes(model, config)
    init_args = (config, study, [s.mask for s in admissible], settings.actuated, settings.squeeze)
    jobs = [(i, settings.seed, settings.samples, settings.t_final) for i in range(settings.trajectories)]
    results = run_jobs(
        init_worker, init_args, run_trajectory, jobs, settings.workers, settings.scheduler, progress, on_plan, store
    )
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
