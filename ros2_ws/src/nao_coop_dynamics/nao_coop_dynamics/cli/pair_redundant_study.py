"""``nao-coop --robot R study --actuated K`` (K > m): a described robot's sets of more motors on
the shared motions (study/pair_redundant_study.py); writes rows.csv, sets.csv and summary.json."""

from __future__ import annotations

import pathlib
import sys

import numpy as np

from nao_coop_dynamics.cli.pair_trajectory import robot_record
from nao_coop_dynamics.cli.study_resume import run_kept
from nao_coop_dynamics.model.eta_weights import eta_unit, eta_variant
from nao_coop_dynamics.study import study_io
from nao_coop_dynamics.study.pair_redundant_study import (
    PairRedundantSettings,
    ratios_to_best_scheme,
    run_pair_redundant_study,
    set_summary,
)
from nao_coop_kinematics.cli.support import UsageError
from nao_coop_kinematics.model.arm_pair import ArmPair
from nao_coop_kinematics.schemes import parse_joint_set_text

SHOWN = 5


def run_pair_redundant_command(args, pair: ArmPair, admissible, out: pathlib.Path, samples: int) -> int:
    """The study of ``pair``'s sets of ``args.actuated`` motors (``args``: trajectories, seed,
    squeeze, mode, workers, scheduler, t_final, eta, resume)."""
    m = len(admissible[0])
    if not m < args.actuated <= pair.n:
        raise UsageError(
            f"--actuated {args.actuated}: {pair.name} has m = {m}: sets of more motors are {m + 1} to {pair.n}"
        )
    if args.mode == "per-scheme":
        raise UsageError("--actuated K > m runs on the shared motions (--mode shared or auto): a set moves as one")
    settings = PairRedundantSettings(
        trajectories=args.trajectories,
        seed=args.seed,
        actuated=args.actuated,
        samples=samples,
        squeeze=2.0 if args.squeeze is None else args.squeeze,
        workers=args.workers,
        scheduler=args.scheduler,
        t_final=args.t_final,
        eta=args.eta,
    )
    variant = eta_variant(pair, args.eta).text
    progress = sys.stderr.isatty()
    kept = run_kept(
        lambda plan, store: run_pair_redundant_study(pair, admissible, settings, progress, on_plan=plan, store=store),
        out,
        {"study": "pair-redundant", "robot": robot_record(pair), "name": pair.name},
        settings,
        args.resume,
    )
    if isinstance(kept, int):
        return kept  # interrupted
    sets, rows = kept.result
    plan, wall, store = kept.plan, kept.wall, kept.store
    summary_sets = set_summary(rows)
    for entry in summary_sets:
        joints = parse_joint_set_text(entry["set"], pair.joint_names, pair.n_first)
        entry["actuated"] = " ".join(pair.joint_names[j] for j in joints)
    study_io.write_csv(out / "rows.csv", rows)
    study_io.write_csv(out / "sets.csv", summary_sets)
    ratios = ratios_to_best_scheme(rows)
    summary = {
        "robot": robot_record(pair),
        "name": pair.name,
        "mode": "shared",
        "mode_reason": "sets of more motors share the trajectory's motion with the schemes they contain",
        "eta_variant": variant,
        "mobility": m,
        "actuated": settings.actuated,
        "sets": len(sets),
        "schemes": len(admissible),
        "squeeze_n": settings.squeeze,
        "trajectories": settings.trajectories,
        "seed": settings.seed,
        "samples": settings.samples,
        "t_final": settings.t_final or pair.description.study.t_final,
        "wall_time_s": wall,
        "workers": plan.workers,
        "workers_why": plan.why,
        "rows": len(rows),
        "within_peaks": sum(r["status"] == "ok" for r in rows),
        "median_ratio_to_best_scheme": float(np.median(ratios)) if ratios else float("nan"),
        "best": summary_sets[:SHOWN],
    }
    study_io.write_json(out / "summary.json", summary)
    store.finish()
    print(
        f"study of {pair.name} with {settings.actuated} motors, eta {variant}: {settings.trajectories} "
        f"trajectories x {len(sets)} sets x {settings.samples} samples in {wall:.1f} s ({plan.words()}); "
        f"{summary['within_peaks']} of {len(rows)} served within the peak torques; least-power eta over the best "
        f"contained scheme's: median {summary['median_ratio_to_best_scheme']:.3g}"
    )
    unit = eta_unit(variant)
    for entry in summary_sets[:SHOWN]:
        print(
            f"  {entry['set']} ({entry['actuated']}): median eta {entry['median_eta']:.3g} {unit}, "
            f"{entry['median_ratio_to_best_scheme']:.3g} of its best scheme's, within the peaks on "
            f"{entry['within_peaks']} of {entry['trajectories']}"
        )
    print(f"wrote {out}/rows.csv, sets.csv, summary.json")
    return 0
