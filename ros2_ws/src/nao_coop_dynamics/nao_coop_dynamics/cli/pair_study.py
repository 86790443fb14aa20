"""``nao-coop study --robot R``: the study of a described pair (study/pair_study.py), its files
and its summary lines. Every output names the mode that ran and the variant of eta."""

from __future__ import annotations

import pathlib
import sys

from nao_coop_dynamics.cli.pair_trajectory import robot_record
from nao_coop_dynamics.cli.study_resume import run_kept
from nao_coop_dynamics.model.eta_weights import eta_unit, eta_variant
from nao_coop_dynamics.study import pair_study_io, study_io
from nao_coop_dynamics.study.pair_study import PairStudySettings, choose_mode, run_pair_study, scheme_summary
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.cli.support import UsageError
from nao_coop_kinematics.model.arm_pair import ArmPair
from nao_coop_kinematics.schemes import parse_joint_set_text

DEFAULT_SAMPLES = 200
SHOWN = 5  # schemes on the summary lines


def run_pair_study_command(args, pair: ArmPair, out: pathlib.Path) -> int:
    """The study of ``pair`` with the command's options; writes power_loss.csv, schemes.csv and
    summary.json to ``out``.

    Raises:
        UsageError: an option that is the paper model's only, or a description without draws.
    """
    draws = pair.description.study
    if draws is None:
        raise UsageError(f"{pair.name}: the description has no study: block (the draws of the random paths)")
    if args.schemes == "paper64":
        raise UsageError("--schemes paper64 is Table 2's, NAO's only: a described robot studies its admissible schemes")
    census = pair_census(pair)
    m = census.mobility.m
    admissible = [v.actuated for v in census.admissible]
    if args.actuated not in (None, m):
        from nao_coop_dynamics.cli.pair_redundant_study import run_pair_redundant_command

        return run_pair_redundant_command(args, pair, admissible, out, args.samples or DEFAULT_SAMPLES)
    if args.squeeze is not None:
        raise UsageError(f"--squeeze goes with sets of more than m = {m} motors (--actuated K > {m})")
    variant = eta_variant(pair, args.eta).text
    mode, why = choose_mode(args.mode, args.trajectories, len(admissible))
    settings = PairStudySettings(
        trajectories=args.trajectories,
        seed=args.seed,
        mode=mode,
        samples=args.samples or DEFAULT_SAMPLES,
        workers=args.workers,
        scheduler=args.scheduler,
        t_final=args.t_final,
        eta=args.eta,
    )
    progress = sys.stderr.isatty()
    kept = run_kept(
        lambda plan, store: run_pair_study(pair, admissible, settings, progress=progress, on_plan=plan, store=store),
        out,
        {"study": "pair", "robot": robot_record(pair), "name": pair.name},
        settings,
        args.resume,
    )
    if isinstance(kept, int):
        return kept  # interrupted
    rows = kept.result
    plan, wall, store = kept.plan, kept.wall, kept.store
    schemes = scheme_summary(rows, draws.eta_bands)
    for entry in schemes:
        actuated = parse_joint_set_text(entry["scheme"], pair.joint_names, pair.n_first)
        entry["actuated"] = " ".join(pair.joint_names[j] for j in actuated)
    study_io.write_csv(out / "power_loss.csv", rows)
    study_io.write_csv(out / "schemes.csv", schemes)
    title = f"{pair.name}: {settings.trajectories} trajectories, {len(admissible)} schemes, mode {mode}"
    unit = eta_unit(variant)
    pair_study_io.figure_distribution(schemes, out / "eta_distribution.png", title, unit)
    pair_study_io.figure_best(schemes, draws.eta_bands, out / "best_schemes.png", title)
    failed = sum(r["status"] != "ok" for r in rows)
    summary = {
        "robot": robot_record(pair),
        "name": pair.name,
        "mode": mode,
        "mode_reason": why,
        "eta_variant": variant,
        "mobility": m,
        "schemes": len(admissible),
        "trajectories": settings.trajectories,
        "seed": settings.seed,
        "samples": settings.samples,
        "t_final": settings.t_final or draws.t_final,
        "eta_bands": list(draws.eta_bands),
        "wall_time_s": wall,
        "workers": plan.workers,
        "workers_why": plan.why,
        "rows": len(rows),
        "not_ok": failed,
        "best": schemes[:SHOWN],
    }
    study_io.write_json(out / "summary.json", summary)
    store.finish()
    print(
        f"study of {pair.name}, mode {mode} ({why}), eta {variant}: {settings.trajectories} trajectories x "
        f"{len(admissible)} schemes x {settings.samples} samples in {wall:.1f} s "
        f"({plan.words()}); {failed} of {len(rows)} paths not ok"
    )
    for entry in schemes[:SHOWN]:
        print(
            f"  {entry['scheme']} ({entry['actuated']}): median eta {entry['median_eta']:.3g}, "
            f"ok on {entry['ok']} of {entry['trajectories']}, {entry['above_peak_torque']} above a peak torque"
        )
    print(f"wrote {out}/power_loss.csv, schemes.csv, eta_distribution.png, best_schemes.png, summary.json")
    return 0
