"""``nao-coop study --actuated K`` (K = 5..10): the redundant study's command.

Called from the ``study`` command of :mod:`cli` when ``--actuated`` is not 4 (it adds the
``--actuated`` and ``--squeeze`` options); the computation is :mod:`redundant_study`.
"""

from __future__ import annotations

import pathlib
import sys

from nao_coop_dynamics.cli.study_resume import run_kept
from nao_coop_dynamics.study.redundant_study import (
    RedundantStudySettings,
    run_redundant_study,
    settings_record,
    summarize,
)
from nao_coop_kinematics.cli.support import UsageError


def run_redundant_command(args, config, study) -> int:
    """Run the study for ``args`` (trajectories, seed, actuated, squeeze, workers, scheduler, out) and
    write rows.csv, summary.json and fig_redundant_k<K>.png to ``args.out``."""
    from nao_coop_dynamics.study import study_io
    from nao_coop_dynamics.study.redundant_study_io import figure_redundant

    if not 5 <= args.actuated <= 10:
        raise UsageError(f"--actuated must be 4 to 10, got {args.actuated}")
    if args.squeeze is not None and not args.squeeze >= 0:
        raise UsageError(f"--squeeze must be a force >= 0 N, got {args.squeeze}")
    if args.schemes != "admissible":
        raise UsageError("--schemes is for the 4-motor study; --actuated runs every admissible set")
    out = pathlib.Path(args.out)
    settings = RedundantStudySettings(
        trajectories=args.trajectories,
        seed=args.seed,
        actuated=args.actuated,
        samples=study.samples,
        t_final=study.t_final,
        workers=args.workers,
        squeeze=2.0 if args.squeeze is None else args.squeeze,
        scheduler=args.scheduler,
    )
    progress = sys.stderr.isatty()
    kept = run_kept(
        lambda plan, store: run_redundant_study(config, study, settings, progress=progress, on_plan=plan, store=store),
        out,
        {"study": "redundant", "robot_config": config.source, "inertia_source": config.inertia_source},
        settings,
        args.resume,
    )
    if isinstance(kept, int):
        return kept  # interrupted
    admissible, rows = kept.result
    plan, wall, store = kept.plan, kept.wall, kept.store
    summary = summarize(rows)
    summary.update(
        {
            "settings": settings_record(settings, study),
            "inertia_source": config.inertia_source,
            "wall_time_s": wall,
            "workers": {"used": plan.workers, "why": plan.why},
            "minimal_schemes": len(admissible),
        }
    )
    study_io.write_csv(out / "rows.csv", rows)
    study_io.write_json(out / "summary.json", summary)
    store.finish()
    figure = out / f"fig_redundant_k{args.actuated}.png"
    figure_redundant(
        rows,
        summary,
        figure,
        f"{args.actuated} motors against the 4-motor schemes they contain: "
        f"{settings.trajectories} trajectories, t_final {settings.t_final:g} s",
    )
    best = summary["best_vs_best"]
    violations = summary["violations"]
    print(
        f"study --actuated {args.actuated}: {settings.trajectories} trajectories, {len(admissible)} 4-motor "
        f"schemes, {summary['pairs']} (path, set) pairs in {wall:.1f} s ({plan.words()})"
    )
    print(
        f"best set / best 4-motor scheme, eta per trajectory: median {best['median']:.3g} "
        f"(quartiles {best['q25']:.3g}-{best['q75']:.3g}); peak-torque violations: "
        f"{violations['pairs_fixed']} of {violations['pairs_over_peak']} pairs served within the peak"
    )
    print(f"wrote {out}/rows.csv, summary.json, {figure.name}")
    return 0
