"""``nao-coop``: two cooperating arms holding one object (Long, Khalil, Caro 2014). The model,
the census of the actuation schemes, analysis at a configuration, the closure's branches,
Table 3, pictures and the URDF; the dynamics study and its report, one trajectory; the node
suite's demo, its bags and the running suite.

The kinematics commands plus the dynamics ones (study, trajectory, demo, hold, bag, render). The
entry point lives here because the dynamics package depends on the kinematics one, not the
other way round.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import pathlib
import sys

import numpy as np

from nao_coop_dynamics.cli import bag_scene as bag_scene_command
from nao_coop_dynamics.cli import render as render_command
from nao_coop_dynamics.cli import report as report_command
from nao_coop_dynamics.cli.study_resume import run_kept
from nao_coop_dynamics.model.eta_weights import VARIANTS
from nao_coop_dynamics.study.study_config import load_study_config
from nao_coop_dynamics.tools import commands as tool_commands
from nao_coop_kinematics.cli import main as kinematics_cli
from nao_coop_kinematics.cli.support import UsageError, load, naming, number, parse_scheme, run, text_file
from nao_coop_kinematics.model.config_io import load_robot_config, load_table2
from nao_coop_kinematics.model.inertia import pinocchio_to_table5
from nao_coop_kinematics.schemes import SchemeTable

ETA_HELP = (
    "with --robot: paper (eq. 48, integral of tau^T tau dt; default) or joule (each tau_j^2 weighted by its "
    "motor's Joule heat, omega_0 / (tau_stall n^2); relative where only the URDF's limits are known)"
)


def _study_config(args):
    study = load_study_config(args.study_config)
    for name in ("samples", "t_final"):
        value = getattr(args, name, None)
        if value is not None and not value > (2 if name == "samples" else 0):
            raise UsageError(f"--{name.replace('_', '-')} must be {'at least 3' if name == 'samples' else 'positive'}")
    return study.with_overrides(samples=args.samples, t_final=args.t_final)


def _output_directory(text: str) -> pathlib.Path:
    """The results' directory, made and checked writable."""
    if not text.strip():
        raise UsageError("--out: an empty path (give the directory for the results)")
    out = pathlib.Path(text)
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".write_test"
        probe.write_text("")
        probe.unlink()
    except OSError as error:
        raise UsageError(f"cannot write to {out}: {error.strerror or error}") from None
    return out


def _paper_eta(pair, eta: str) -> None:
    if pair is None and eta != "paper":
        raise UsageError(f"--eta {eta}: for described robots so far (the paper's model: eq. 48's eta)")


def _cmd_study(args) -> int:
    from nao_coop_dynamics.study import study_io
    from nao_coop_dynamics.study.study import (
        StudySettings,
        band_counts,
        band_labels,
        mirror_comparison,
        ranking,
        recommend,
        run_study,
        settings_record,
        torque_violations,
    )
    from nao_coop_kinematics.cli.robot_options import robot_pair

    pair = robot_pair(args)
    if pair is None and args.mode != "auto":
        raise UsageError(f"--mode {args.mode}: the modes are for described robots (the paper's model: its own study)")
    _paper_eta(pair, args.eta)
    if args.scheduler is not None and not args.scheduler.startswith(("tcp://", "tls://")):
        raise UsageError(f"--scheduler: expected tcp://HOST:PORT or tls://HOST:PORT, got {args.scheduler!r}")
    if pair is not None:
        from nao_coop_dynamics.cli.pair_study import run_pair_study_command

        return run_pair_study_command(args, pair, _output_directory(args.out))
    config = load_robot_config(args.config, inertia_source=args.inertia_source)
    table = SchemeTable(load_table2())
    study = _study_config(args)
    out = _output_directory(args.out)
    if args.actuated not in (None, 4):
        from nao_coop_dynamics.cli.redundant_study import run_redundant_command

        return run_redundant_command(args, config, study)

    settings = StudySettings(
        trajectories=args.trajectories,
        seed=args.seed,
        schemes=args.schemes,
        samples=study.samples,
        t_final=study.t_final,
        workers=args.workers,
        scheduler=args.scheduler,
    )
    progress = sys.stderr.isatty()
    kept = run_kept(
        lambda plan, store: run_study(config, study, table, settings, progress=progress, on_plan=plan, store=store),
        out,
        {"study": "paper", "robot_config": config.source, "inertia_source": config.inertia_source},
        settings,
        args.resume,
    )
    if isinstance(kept, int):
        return kept  # interrupted
    schemes, rows = kept.result
    plan, wall, store = kept.plan, kept.wall, kept.store
    bands = band_counts(rows, schemes, study.bands)
    violations = torque_violations(rows, schemes)
    ranked = ranking(bands, violations)
    study_io.write_csv(out / "power_loss.csv", rows)
    study_io.write_csv(out / "bands.csv", bands)
    study_io.write_csv(out / "torque_violations.csv", violations)
    title = f"{settings.trajectories} trajectories, t_final {settings.t_final:g} s, inertia {config.inertia_source}"
    study_io.figure14(bands, band_labels(study.bands), out / "fig14.png", "Power loss: " + title)
    study_io.figure15(violations, out / "fig15.png", "Torque limits: " + title)
    import mcap
    import pinocchio
    import scipy

    summary = {
        "settings": settings_record(settings, study),
        "inertia_source": config.inertia_source,
        "robot_config": config.source,
        "versions": {
            "numpy": np.__version__,
            "pinocchio": pinocchio.__version__,
            "scipy": scipy.__version__,
            "mcap": getattr(mcap, "__version__", "unknown"),
            "python": sys.version.split()[0],
        },
        "wall_time_s": wall,
        "workers": {"used": plan.workers, "why": plan.why},
        "schemes": len(schemes),
        "rows": len(rows),
        "failed": sum(r["status"] != "ok" for r in rows),
        "ranking": ranked,
        "recommended": recommend(ranked),
        "mirror_pairs": mirror_comparison(rows, schemes) if args.schemes == "all" else [],
    }
    study_io.write_json(out / "summary.json", summary)
    store.finish()
    best = summary["recommended"]
    print(
        f"study: {settings.trajectories} trajectories x {len(schemes)} schemes x {settings.samples} samples "
        f"in {wall:.1f} s ({plan.words()}); {summary['failed']} closure failures or branch jumps"
    )
    if best:
        print(
            f"recommended: no. {best['paper_number']} {best['run_mask']} "
            f"({best['peak_violations']} peak-torque violations, median eta {best['median_eta']:.3g})"
        )
    print(f"wrote {out}/power_loss.csv, bands.csv, torque_violations.csv, fig14.png, fig15.png, summary.json")
    return 0


def trajectory_record(config, table, study, scheme, seed: int) -> dict:
    """One trajectory with all that is needed to recompute it independently."""
    from nao_coop_dynamics.study.study import admissible_schemes
    from nao_coop_dynamics.study.trajectory import PathEvaluator, random_case
    from nao_coop_kinematics.model.model import build_model

    model = build_model(config)
    admissible = admissible_schemes(model, config)
    if scheme not in admissible:
        raise UsageError(f"scheme {scheme} is inadmissible: it cannot move the object")
    rng = np.random.default_rng([seed, 0])
    case = random_case(
        model, config.lower_mdh, config.upper_mdh, admissible, study.mass_range, study.side_range, study.end_spread, rng
    )
    evaluator = PathEvaluator.for_study(model, config, study)
    grasped = evaluator.grasped_model(case)
    result = evaluator.evaluate(case, scheme, study.t_final, study.samples, model=grasped, keep_samples=True)
    if result.status != "ok":
        raise UsageError(f"scheme {scheme} on seed {seed}: {result.status} ({result.reason})")
    bodies = []
    for j in range(1, 11):
        # the links as the model has them, without the object (it is listed on its own)
        inertia = model.inertias[j]
        column = pinocchio_to_table5(inertia, j)
        bodies.append(
            {
                "name": f"link{j}",
                "frame": f"mdh_{j}",
                "mass": column.mass,
                "first_moment": column.first_moment.tolist(),
                "inertia_origin": column.inertia_origin.tolist(),
            }
        )
    obj = pinocchio_to_table5(case.grasped.as_pinocchio(), 5)
    bodies.append(
        {
            "name": "object",
            "frame": "mdh_5",
            "mass": obj.mass,
            "first_moment": obj.first_moment.tolist(),
            "inertia_origin": obj.inertia_origin.tolist(),
        }
    )
    placement = grasped.frames[grasped.getFrameId("mdh_11")].placement
    return {
        "scheme": {"mask": scheme.mask, "actuated": scheme.joint_numbers, "paper_number": table.number(scheme)},
        "seed": seed,
        "t_final": study.t_final,
        "inertia_source": config.inertia_source,
        "gravity": config.gravity.tolist(),
        "bodies": bodies,
        "T_5_11": placement.homogeneous.tolist(),
        "eta": result.eta,
        "flags": sorted(result.flags),
        "samples": [
            {"t": float(t), "q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(), "tau": tau.tolist()}
            for t, q, qd, qdd, tau in zip(result.t, result.q, result.qd, result.qdd, result.tau)
        ],
    }


def _cmd_trajectory(args) -> int:
    from nao_coop_kinematics.cli.robot_options import robot_pair

    if (pair := robot_pair(args)) is not None:
        from nao_coop_dynamics.cli.pair_trajectory import pair_trajectory_record

        record = pair_trajectory_record(pair, args.scheme, args.seed, args.t_final, args.samples, args.eta)
        return _print_trajectory(record, args.format)
    _paper_eta(None, args.eta)
    config, _, table = load(args)
    study = _study_config(args)
    scheme = parse_scheme(args.scheme, table, config)
    record = trajectory_record(config, table, study, scheme, args.seed)
    return _print_trajectory(record, args.format)


def _print_trajectory(record: dict, fmt: str) -> int:
    if fmt == "json":
        print(json.dumps(record))
        return 0
    out = io.StringIO()
    writer = csv.writer(out)
    joints = record.get("joints") or [str(j) for j in range(1, 11)]
    writer.writerow(["t"] + [f"{k}{j}" for k in ("q", "qd", "qdd", "tau") for j in joints])
    for sample in record["samples"]:
        writer.writerow([sample["t"], *sample["q"], *sample["qd"], *sample["qdd"], *sample["tau"]])
    print(out.getvalue(), end="")
    return 0


def _cmd_demo(args) -> int:
    from nao_coop_dynamics.cli.demo import main as demo_main
    from nao_coop_kinematics.cli.robot_options import nodes_config

    with nodes_config(args):  # --config reaches the nodes, not only this process
        return _run_demo(demo_main, args)


def _run_demo(demo_main, args) -> int:
    from nao_coop_kinematics.cli.robot_options import nodes_robot

    return demo_main(
        lockstep=args.lockstep,
        out=args.out,
        engine=args.engine,
        scene=not args.no_scene,
        compare=args.compare_engines,
        compose=not args.separate,
        motor_fault=args.motor_fault,
        robot=nodes_robot(args, "demo"),
    )


def _suite_parameters(path: str | None) -> dict:
    """The controller's parameters from a suite params file (default config/suite.yaml), checked
    against its schema (nodes/controller.yaml)."""
    import dataclasses

    from nao_coop_dynamics.cli.suite_params import controller_parameters
    from nao_coop_dynamics.model.suite import load_suite

    return dataclasses.asdict(controller_parameters(path, *load_suite()))


def _cmd_hold(args) -> int:
    from nao_coop_dynamics.model.motor_heat import heat_coefficients
    from nao_coop_dynamics.model.suite import suite_dynamics
    from nao_coop_dynamics.model.thermal_config import load_thermal_config
    from nao_coop_dynamics.study.study import admissible_schemes
    from nao_coop_dynamics.study.thermal_hold import hold_schemes, hold_study, hold_text, thermal_record

    config, model, table = load(args)
    thermal = load_thermal_config(args.thermal)  # the cheap files first, the census after
    params = _suite_parameters(args.params_file)
    mass = params["object_mass"] if args.mass is None else args.mass
    chosen = args.start or params["initial_scheme"]
    start = None if chosen == "auto" else parse_scheme(chosen, table, config)
    dynamics = suite_dynamics(config, params["grasp_nao"], mass, params["object_sides"], params["model_armature"])
    q = config.from_nao(np.asarray(params["grasp_nao"], float))
    candidates, skipped = hold_schemes(
        dynamics, q, admissible_schemes(model, config), table, heat_coefficients(config.motors)
    )
    masks = [c.scheme for c in candidates]
    if start is not None and start not in masks:
        raise UsageError(
            f"--start: scheme {start} cannot hold the object here (inadmissible, or singular at the grasp)"
        )
    first = None if start is None else masks.index(start)
    record = hold_study(candidates, thermal.joint_model(), config.joint_names, args.duration, first)
    record = {
        "configuration": {
            "grasp_nao": list(params["grasp_nao"]),
            "object_mass": mass,
            "object_sides": list(params["object_sides"]),
        },
        "thermal": thermal_record(thermal),
        "skipped": [{"mask": s.mask, "status": status} for s, status in skipped],
    } | record
    print(json.dumps(record) if args.format == "json" else hold_text(record))
    return 0


def bag_directory(text: str) -> str:
    """An argparse ``type``: an existing directory (a rosbag2 bag is one)."""
    path = pathlib.Path(text)
    if not path.exists():
        raise argparse.ArgumentTypeError(f"{text}: no such bag directory")
    if not path.is_dir():
        raise argparse.ArgumentTypeError(
            f"{text}: not a bag (a rosbag2 bag is a directory with metadata.yaml and an .mcap file)"
        )
    return text


def _cmd_bag(args) -> int:
    import struct

    from nao_coop_dynamics.bags.reader import BagFormatError

    # recompute: the parameters file is checked first (it is cheap, the bag is not)
    params = _suite_parameters(args.params_file) if args.action == "recompute" else {}
    try:
        return _bag_action(args, params)
    except BagFormatError as error:
        raise UsageError(naming(args.bag, error)) from None
    except struct.error as error:  # the MCAP reader on a file cut inside a record header
        raise UsageError(f"{args.bag}: unreadable or truncated MCAP ({error})") from None


def _bag_action(args, params: dict) -> int:
    from nao_coop_dynamics.bags.reader import read_messages, verify

    if args.action == "scene":
        return bag_scene_command.run(args)
    if args.action == "repair":
        from nao_coop_dynamics.bags.repair import repair

        result = repair(args.bag)
        print(
            f"{args.bag}: rebuilt with {result['messages']} messages on {result['topics']} topics"
            + (" (the file was cut: its last, incomplete record dropped)" if result["file_was_cut"] else "")
        )
    contents = verify(args.bag)
    if args.action in ("verify", "info", "repair"):
        for topic in sorted(contents.counts):
            print(f"{topic:32s} {contents.types[topic]:40s} {contents.counts[topic]:7d}")
        print(
            f"{args.bag}: {contents.messages} messages on {len(contents.counts)} topics; metadata.yaml agrees; "
            f"every message decodes (rclpy) and rosbags reads it"
        )
        return 0
    from nao_coop_dynamics.bags.analysis import recompute_torques
    from nao_coop_dynamics.model.suite import load_suite, suite_dynamics
    from nao_coop_kinematics.schemes import SchemeError

    config, table = load_suite()
    try:
        table.parse(params["initial_scheme"], config.joint_names)
    except SchemeError as error:
        raise UsageError(f"{args.params_file or 'config/suite.yaml'}: initial_scheme: {error}") from None
    dynamics = suite_dynamics(
        config, params["grasp_nao"], params["object_mass"], params["object_sides"], params["model_armature"]
    )
    try:
        messages = list(read_messages(args.bag))
        result = recompute_torques(
            messages,
            config,
            table,
            dynamics,
            params["kp"],
            params["kd"],
            params["initial_scheme"],
            params["reference_tolerance"],
        )
    except SchemeError as error:
        raise UsageError(f"{args.bag}: {error}") from None
    except (KeyError, ValueError, TypeError, AttributeError) as error:  # a bag of other topics or fields
        if type(error).__name__ == "BagFormatError":
            raise
        raise UsageError(f"{args.bag}: not a recording of the suite ({type(error).__name__}: {error})") from None
    print(
        f"{args.bag}: {result.compared} commands recomputed from the recorded joint_states and reference "
        f"({result.skipped} without their inputs in the bag); largest difference {result.max_abs_difference:.3e} N m"
    )
    if result.compared == 0 or result.max_abs_difference > args.tolerance:
        print(
            f"nao-coop: recomputed torques differ from the recorded ones by more than {args.tolerance:g} N m"
            if result.compared
            else "nao-coop: no command could be recomputed",
            file=sys.stderr,
        )
        return 1
    return 0


# documented caps of the numeric options (a larger run is a typo, or a job for a cluster)
# (one trajectory of 10000 samples: about 20 s and 8 MB of JSON on a busy 2-core machine)
MAX_TRAJECTORIES, MAX_SAMPLES, MAX_T_FINAL = 100_000, 10_000, 3600.0
SEED = number(0, 2**32 - 1, integer=True, what="seed")
SAMPLES = number(3, MAX_SAMPLES, integer=True, what="samples")
T_FINAL = number(1e-3, MAX_T_FINAL, what="t_final [s]")


def build_parser() -> argparse.ArgumentParser:
    parser, commands = kinematics_cli.new_parser(__doc__)
    parser.add_global_argument(
        "--study-config", type=text_file("study YAML"), help="study YAML (default: config/study.yaml)"
    )
    kinematics_cli.add_commands(commands)

    study = commands.add_parser("study", help="power loss and torque limits of every scheme (Fig. 14-15)")
    study.add_argument(
        "--trajectories",
        type=number(1, MAX_TRAJECTORIES, integer=True, what="trajectories"),
        default=300,
        help=f"random trajectories (default 300, at most {MAX_TRAJECTORIES})",
    )
    study.add_argument("--seed", type=SEED, default=0, help="seed of the random trajectories (default 0)")
    study.add_argument(
        "--schemes",
        choices=["admissible", "paper64", "all"],
        default="admissible",
        help="admissible: Table 2's admissible schemes, one per mirror pair (default); paper64: the 64 the paper "
        "studied; all: every admissible scheme and its mirror",
    )
    study.add_argument(
        "--samples", type=SAMPLES, help=f"samples per trajectory (default: config/study.yaml; 3 to {MAX_SAMPLES})"
    )
    study.add_argument(
        "--t-final",
        type=T_FINAL,
        help=f"duration of a trajectory, s (default: config/study.yaml; at most {MAX_T_FINAL:g})",
    )
    study.add_argument(
        "--workers",
        type=number(1, 256, integer=True, what="workers"),
        help="worker processes of the embedded Dask cluster, on 127.0.0.1 (default: chosen by the size of the "
        "job, after the first trajectory; 1: in this process; at most 256)",
    )
    study.add_argument("--scheduler", help="run on an existing Dask cluster instead: tcp://HOST:PORT or tls://...")
    study.add_argument("--out", required=True, help="directory for the results")
    study.add_argument(
        "--actuated",
        type=number(1, 16, integer=True, what="motors"),
        default=None,
        metavar="K",
        help="motors: 4 (the paper's study; default) or 5-10 (each set against the 4-motor schemes it contains); "
        "a described robot: its m (default) or m+1 to N, each set on the shared motions",
    )
    study.add_argument(
        "--squeeze",
        type=number(0.0, 100.0, what="squeeze [N]"),
        help="with --actuated: squeeze target, N (default 2; 0: none; at most 100)",
    )
    study.add_argument(
        "--mode",
        choices=["auto", "per-scheme", "shared"],
        default="auto",
        help="with --robot: per-scheme (each scheme on its own path, the paper's study), shared (one motion "
        "per trajectory, every scheme's torques on it) or auto (shared above 100000 per-scheme paths; default)",
    )
    study.add_argument("--eta", choices=VARIANTS, default="paper", help=ETA_HELP)
    study.add_argument(
        "--resume",
        action="store_true",
        help="finish an interrupted study in --out: the trajectories it kept are not run again (same options)",
    )
    study.set_defaults(run=_cmd_study, any_robot=True)

    trajectory = commands.add_parser("trajectory", help="one trajectory, exported for independent checks")
    trajectory.add_argument(
        "--scheme", required=True, help="an admissible scheme: a mask, a Table 2 number or joint names"
    )
    trajectory.add_argument(
        "--seed", type=SEED, required=True, help="the random object and path: trajectory 0 of study --seed SEED"
    )
    trajectory.add_argument("--t-final", type=T_FINAL, help=f"duration, s (at most {MAX_T_FINAL:g})")
    trajectory.add_argument("--samples", type=SAMPLES, help=f"samples (3 to {MAX_SAMPLES})")
    trajectory.add_argument("--eta", choices=VARIANTS, default="paper", help=ETA_HELP)
    trajectory.add_argument(
        "--format",
        choices=["json", "csv"],
        default="json",
        help="JSON with the bodies and the samples (default), or CSV of the samples alone",
    )
    trajectory.set_defaults(run=_cmd_trajectory, any_robot=True)

    demo = commands.add_parser("demo", help="the node suite on the demo trajectory, with a scheme switch")
    demo.add_argument("--lockstep", action="store_true", help="on simulated time, deterministic steps")
    demo.add_argument(
        "--out", help="the run's new or empty directory: bag/, logs/, plot.png, summary.json (default bags/demo_<time>)"
    )
    demo.add_argument(
        "--engine",
        choices=["mujoco", "exact"],
        default="mujoco",
        help="the simulated arms: MuJoCo (default, an independent engine) or the project's exact KKT",
    )
    demo.add_argument("--no-scene", action="store_true", help="without the scene node (markers) in the bag")
    demo.add_argument(
        "--motor-fault",
        action="append",
        default=[],
        metavar="JOINT:T",
        help="cut joint JOINT's motor (a NAO name or 1-10) at T s of simulated time; repeatable",
    )
    demo.add_argument(
        "--compare-engines", action="store_true", help="then the other engine in lock-step, and both engines' tracking"
    )
    layout = demo.add_mutually_exclusive_group()
    layout.add_argument(
        "--composed",
        dest="separate",
        action="store_false",
        help="the driver and the controller in one process (control_loop; the default)",
    )
    layout.add_argument(
        "--separate", action="store_true", help="the driver and the controller in processes of their own"
    )
    demo.set_defaults(run=_cmd_demo, separate=False, any_robot=True)

    hold = commands.add_parser("hold", help="how long each scheme holds the object still before a motor overheats")
    hold.add_argument(
        "--duration", type=number(1.0, 86400.0, what="duration [s]"), default=600.0, help="the hold, s (default 600)"
    )
    hold.add_argument(
        "--start",
        help="the scheme the rotation starts from: a mask, a Table 2 number or joint names; auto: the rotation's "
        "own choice (default: the params file's initial_scheme)",
    )
    hold.add_argument(
        "--mass", type=number(0.0, 10.0, what="mass [kg]"), help="the object's mass, kg (default: the params file's)"
    )
    hold.add_argument(
        "--params-file",
        type=text_file("ROS 2 parameters YAML"),
        help="the grasp and the object held (default: config/suite.yaml)",
    )
    hold.add_argument(
        "--thermal", type=text_file("thermal YAML"), help="motor thermal data (default: config/thermal/nao_t14.yaml)"
    )
    hold.add_argument("--format", choices=["text", "json"], default="text", help="a table (default) or JSON")
    hold.set_defaults(run=_cmd_hold)

    bag = commands.add_parser("bag", help="check a recorded bag, recompute its torques, or add the scene to it")
    bag.add_argument(
        "action",
        choices=["verify", "info", "recompute", "repair", "scene"],
        help="verify or info: its topics and counts, every message decoded; recompute: its torques from "
        "its inputs; repair: rebuild a cut recording; scene: add the scene (--out)",
    )
    bag.add_argument("bag", type=bag_directory, help="the rosbag2 directory")
    bag.add_argument(
        "--params-file",
        type=text_file("ROS 2 parameters YAML"),
        help="suite parameters the run used (default: config/suite.yaml)",
    )
    bag.add_argument(
        "--tolerance",
        type=number(0.0, 1e6, what="tolerance [N m]"),
        default=1e-9,
        help="recompute: largest accepted difference [N m] (0 to 1e6)",
    )
    bag_scene_command.add_arguments(bag)
    bag.set_defaults(run=_cmd_bag)

    render_command.register(commands)
    report_command.register(commands)
    tool_commands.register(commands)
    return parser


def main(argv: list[str] | None = None) -> int:
    return run(build_parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
