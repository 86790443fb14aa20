"""The actuation-scheme study of Section 8.2 (Fig. 14-15), for every admissible scheme.

Each trajectory is a new random object and path (seeded by (seed, index), so the result
does not depend on how trajectories are shared among worker processes); every selected
scheme runs on it, each path in one call of the compiled kernel. Pure computation: files
are written by :mod:`study_io`.

Where it runs (:mod:`study_jobs`): in this process (one worker), on an embedded Dask
``LocalCluster`` of N worker processes whose scheduler listens on 127.0.0.1 only (the
default), or on an existing Dask cluster given by its scheduler address. Rows come back
ordered by trajectory whatever ran them.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from scipy import stats

from nao_coop_dynamics.study.study_config import StudyConfig
from nao_coop_dynamics.study.study_jobs import run_jobs
from nao_coop_dynamics.study.trajectory import PathEvaluator, random_case
from nao_coop_kinematics.analysis.census import census, sample_closed_configurations
from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.model.robot_config import RobotConfig
from nao_coop_kinematics.schemes import Scheme, SchemeTable, all_schemes

SCHEME_SETS = ("admissible", "paper64", "all")
# Table 2 numbers that the paper could not test: their printed mask and its mirror both
# actuate joint 10, its cut joint (Section 8.2)
PAPER_UNTESTED = (24, 44, 57, 66, 67, 69, 72)
CENSUS_SAMPLES = 30
CENSUS_SEED = 0


@dataclass(frozen=True)
class StudyScheme:
    """A scheme of the study: the Table 2 number it stands for, and the mask actually run."""

    paper_number: int
    mask: str  # as listed (printed in Table 2, or one of the 210)
    run_mask: str  # what runs (the mirror, for paper64's schemes that actuate joint 10)


def admissible_schemes(model, config: RobotConfig) -> list[Scheme]:
    """The admissible schemes of the 210, by the census (fixed seed: deterministic)."""
    samples = sample_closed_configurations(model, config.lower_mdh, config.upper_mdh, CENSUS_SAMPLES, CENSUS_SEED)
    return [v.scheme for v in census(samples, all_schemes()) if v.admissible]


def select_schemes(which: str, table: SchemeTable, admissible: list[Scheme]) -> list[StudyScheme]:
    if which not in SCHEME_SETS:
        raise ValueError(f"unknown scheme set {which!r} (known: {', '.join(SCHEME_SETS)})")
    allowed = set(admissible)
    if which == "all":
        return [
            StudyScheme(table.number(s), s.mask, s.mask) for s in sorted(allowed, key=lambda s: (table.number(s), s))
        ]
    chosen = []
    for scheme in table.distinct():
        number = table.number(scheme)
        if scheme not in allowed:
            continue
        if which == "paper64":
            if number in PAPER_UNTESTED:
                continue
            run = scheme.mirror() if 9 in scheme.actuated else scheme
            chosen.append(StudyScheme(number, scheme.mask, run.mask))
        else:
            chosen.append(StudyScheme(number, scheme.mask, scheme.mask))
    return chosen


@dataclass(frozen=True)
class StudySettings:
    trajectories: int
    seed: int
    schemes: str
    samples: int
    t_final: float
    workers: int | None  # None: chosen by the size of the job (study_jobs.plan_workers)
    scheduler: str | None = None  # address of an existing Dask scheduler; None: workers here


# ------------------------------------------------------------------ the workers
_WORKER: dict = {}


def _init_worker(
    config: RobotConfig, study: StudyConfig, admissible_masks: list[str], schemes: list[StudyScheme]
) -> None:
    from nao_coop_kinematics.schemes import parse_mask

    model = build_model(config)
    _WORKER.update(
        config=config,
        study=study,
        model=model,
        admissible=[parse_mask(m) for m in admissible_masks],
        schemes=schemes,
        run=[parse_mask(s.run_mask) for s in schemes],
        evaluator=PathEvaluator.for_study(model, config, study),
    )


def trajectory_case(model, config, study, admissible, seed: int, index: int):
    """The random case (object, end configurations) of trajectory ``index``: its own seed
    (seed, index), so that every study that draws it (the minimal one, the redundant one)
    gets the same motion."""
    rng = np.random.default_rng([seed, index])
    return random_case(
        model,
        config.lower_mdh,
        config.upper_mdh,
        admissible,
        study.mass_range,
        study.side_range,
        study.end_spread,
        rng,
        index=index,
    )


def run_trajectory(args: tuple[int, int, int, float]) -> list[dict]:
    """All the study's schemes on trajectory ``index`` (its own seed: (seed, index))."""
    index, seed, samples, t_final = args
    w = _WORKER
    config, study = w["config"], w["study"]
    case = trajectory_case(w["model"], config, study, w["admissible"], seed, index)
    evaluator: PathEvaluator = w["evaluator"]
    kernel = evaluator.kernel(case)  # one compiled chain for all the schemes of this case
    rows = []
    for listed, scheme in zip(w["schemes"], w["run"]):
        result = evaluator.evaluate(case, scheme, t_final, samples, kernel=kernel)
        rows.append(
            {
                "trajectory": index,
                "paper_number": listed.paper_number,
                "mask": listed.mask,
                "run_mask": listed.run_mask,
                "status": result.status,
                "near_singular": "near_singular" in result.flags,
                "out_of_range": "out_of_range" in result.flags,
                "eta": result.eta,
                "min_sigma": result.min_sigma,
                "peak_exceeded": result.peak_exceeded,
                "nominal_exceeded": result.nominal_exceeded,
                "speed_exceeded": result.speed_exceeded,
                "max_torque_ratio": result.max_torque_ratio,
                "object_mass": case.grasped.mass,
                "reason": result.reason,
            }
        )
    return rows


def run_study(
    config: RobotConfig,
    study: StudyConfig,
    table: SchemeTable,
    settings: StudySettings,
    progress: bool = False,
    on_plan=None,
    store=None,
) -> tuple[list[StudyScheme], list[dict]]:
    """Rows of (trajectory, scheme) results, ordered by trajectory then scheme.

    Args:
        config, study, table: the robot, the study's distributions, Table 2.
        settings: what to run; ``workers`` <= 1 with no ``scheduler`` runs in this process,
            ``workers`` > 1 on an embedded LocalCluster (127.0.0.1), ``scheduler`` on that cluster.
        progress: show a progress bar on stderr.

    Returns:
        (the schemes of the study, the rows).
    """
    model = build_model(config)
    admissible = admissible_schemes(model, config)
    schemes = select_schemes(settings.schemes, table, admissible)
    init_args = (config, study, [s.mask for s in admissible], schemes)
    jobs = [(i, settings.seed, settings.samples, settings.t_final) for i in range(settings.trajectories)]
    results = run_jobs(
        _init_worker, init_args, run_trajectory, jobs, settings.workers, settings.scheduler, progress, on_plan, store
    )
    return schemes, [row for rows in results for row in rows]


# ------------------------------------------------------------------ aggregation
def band_counts(rows: list[dict], schemes: list[StudyScheme], edges: tuple[float, ...]) -> list[dict]:
    """Per scheme: trajectories per band of eta (Fig. 14), and the failures counted apart."""
    labels = band_labels(edges)
    out = []
    for scheme in schemes:
        mine = [r for r in rows if r["mask"] == scheme.mask and r["run_mask"] == scheme.run_mask]
        etas = np.array([r["eta"] for r in mine], dtype=float)
        finite_or_inf = etas[~np.isnan(etas)]  # an exact singularity is inf: the top band
        counts = np.bincount(np.searchsorted(edges, finite_or_inf, side="right"), minlength=len(edges) + 1)
        record = {"paper_number": scheme.paper_number, "mask": scheme.mask, "run_mask": scheme.run_mask}
        record.update({label: int(c) for label, c in zip(labels, counts)})
        record.update(
            {
                "failed": int(np.isnan(etas).sum()),
                "closure_failure": sum(r["status"] == "closure_failure" for r in mine),
                "branch_jump": sum(r["status"] == "branch_jump" for r in mine),
                "near_singular": sum(r["near_singular"] for r in mine),
                "out_of_range": sum(r["out_of_range"] for r in mine),
                "median_eta": float(np.median(finite_or_inf)) if finite_or_inf.size else math.nan,
            }
        )
        out.append(record)
    return out


def band_labels(edges: tuple[float, ...]) -> list[str]:
    def fmt(x):
        return f"{x:g}"

    return [f"<{fmt(edges[0])}"] + [f"{fmt(a)}-{fmt(b)}" for a, b in zip(edges, edges[1:])] + [f">{fmt(edges[-1])}"]


def torque_violations(rows: list[dict], schemes: list[StudyScheme]) -> list[dict]:
    """Per scheme: trajectories whose torque exceeds the peak or the nominal torque (Fig. 15)."""
    out = []
    for scheme in schemes:
        mine = [
            r for r in rows if r["mask"] == scheme.mask and r["run_mask"] == scheme.run_mask and r["status"] == "ok"
        ]
        out.append(
            {
                "paper_number": scheme.paper_number,
                "mask": scheme.mask,
                "run_mask": scheme.run_mask,
                "evaluated": len(mine),
                "peak": sum(r["peak_exceeded"] for r in mine),
                "nominal": sum(r["nominal_exceeded"] for r in mine),
                "speed": sum(r["speed_exceeded"] for r in mine),
            }
        )
    return out


def mirror_comparison(rows: list[dict], schemes: list[StudyScheme], alpha: float = 0.01) -> list[dict]:
    """For each mirror pair both in the study: median per-trajectory ratio of eta and a
    two-sample Kolmogorov-Smirnov test of the two eta distributions (finite values).
    ``differs``: p below alpha / number of pairs (Bonferroni)."""
    from nao_coop_kinematics.schemes import parse_mask

    by_mask = {s.run_mask: s for s in schemes}
    eta = {}
    for r in rows:
        eta.setdefault(r["run_mask"], {})[r["trajectory"]] = r["eta"]
    pairs = []
    seen = set()
    for mask in by_mask:
        mirror = parse_mask(mask).mirror().mask
        if mirror == mask or mirror not in by_mask or mirror in seen:
            continue
        seen.update({mask, mirror})
        a, b = eta[mask], eta[mirror]
        common = [t for t in a if np.isfinite(a[t]) and np.isfinite(b.get(t, np.nan))]
        a_values = np.array([a[t] for t in a if np.isfinite(a[t])])
        b_values = np.array([b[t] for t in b if np.isfinite(b[t])])
        ratio = float(np.median([a[t] / b[t] for t in common])) if common else math.nan
        p = float(stats.ks_2samp(a_values, b_values).pvalue) if a_values.size and b_values.size else math.nan
        pairs.append(
            {
                "mask": mask,
                "mirror_mask": mirror,
                "paper_number": by_mask[mask].paper_number,
                "trajectories_both_finite": len(common),
                "median_ratio": ratio,
                "ks_pvalue": p,
            }
        )
    threshold = alpha / max(1, len(pairs))
    for pair in pairs:
        pair["differs"] = bool(np.isfinite(pair["ks_pvalue"]) and pair["ks_pvalue"] < threshold)
    return pairs


def kinematic_reasons(scheme: Scheme) -> list[str]:
    """The kinematic criteria of Section 9 this scheme meets."""
    a = set(scheme.actuated)
    reasons = []
    if a & {0, 5}:
        reasons.append("actuates joint 1 or 6 (admissible: no free rotation about A1A2)")
    if not {1, 6} <= a:
        reasons.append("does not actuate both q2 and q7 (no actuation singularity at theta1 = theta6)")
    if a & {2, 4} and a & {7, 9}:
        reasons.append("actuates q3 or q5 and q8 or q10 (no loss of stiffness at the arm singularities)")
    if scheme.cooperative:
        reasons.append("motors in both arms")
    return reasons


def ranking(bands: list[dict], violations: list[dict]) -> list[dict]:
    """Schemes ordered by peak-torque violations, then median eta."""
    peak = {(v["mask"], v["run_mask"]): v["peak"] for v in violations}
    ranked = sorted(
        bands,
        key=lambda b: (peak[(b["mask"], b["run_mask"])], b["median_eta"] if np.isfinite(b["median_eta"]) else math.inf),
    )
    return [
        {
            "paper_number": b["paper_number"],
            "mask": b["mask"],
            "run_mask": b["run_mask"],
            "peak_violations": peak[(b["mask"], b["run_mask"])],
            "median_eta": b["median_eta"],
        }
        for b in ranked
    ]


def recommend(ranked: list[dict]) -> dict:
    """The best-ranked scheme that meets all the kinematic criteria of Section 9."""
    from nao_coop_kinematics.schemes import parse_mask

    for entry in ranked:
        scheme = parse_mask(entry["run_mask"])
        reasons = kinematic_reasons(scheme)
        if len(reasons) == 4:
            return {
                **entry,
                "kinematic_reasons": reasons,
                "dynamic_reasons": [
                    f"{entry['peak_violations']} trajectories over the peak torque",
                    f"median power loss {entry['median_eta']:.3g} N^2 m^2 s",
                ],
            }
    return {}


def settings_record(settings: StudySettings, study: StudyConfig) -> dict:
    record = asdict(settings)
    record.update(
        {
            "study_config": study.source,
            "mass_range": study.mass_range,
            "box_sides": study.side_range,
            "end_spread": study.end_spread,
            "branch_jump": study.branch_jump,
            "near_singular_sigma": study.near_singular_sigma,
            "bands": study.bands,
            "passive_friction": asdict(study.friction),
        }
    )
    return record
