"""The argparse wiring of ``nao-coop run``, ``set-scheme``, ``watch`` and ``up``."""

from __future__ import annotations

import argparse
import sys


def _run(args: argparse.Namespace) -> int:
    from nao_coop_dynamics.tools.launcher import LaunchError, exec_node
    from nao_coop_kinematics.cli.support import UsageError

    try:
        exec_node(args.package, args.executable, list(args.args))
    except LaunchError as error:
        raise UsageError(str(error)) from None
    return 0  # not reached: exec replaced the process


def _set_scheme(args: argparse.Namespace) -> int:
    from nao_coop_dynamics.tools.set_scheme import call
    from nao_coop_kinematics.cli.robot_options import nodes_robot
    from nao_coop_kinematics.cli.support import UsageError, parse_scheme
    from nao_coop_kinematics.model.config_io import load_robot_config, load_table2
    from nao_coop_kinematics.schemes import SchemeError, SchemeTable

    # the same parse as the manager's: a typo is bad input here, not a refusal there
    robot = nodes_robot(args, "set-scheme")
    if robot:  # --robot R: R's masks and joint names
        from nao_coop_kinematics.runtime.suite_robot import load_described_robot

        try:
            load_described_robot(robot).parse(args.scheme)
        except SchemeError as error:
            raise UsageError(str(error)) from None
    else:
        config = load_robot_config(args.config, inertia_source=args.inertia_source)
        parse_scheme(args.scheme, SchemeTable(load_table2()), config)
    code, line, answered = call(
        args.scheme, args.strictness, not args.at_rest, args.timeout, args.switch_timeout, args.service
    )
    print(line if answered else f"nao-coop: {line}", file=sys.stdout if answered else sys.stderr)
    return code


def _watch(args: argparse.Namespace) -> int:
    from nao_coop_dynamics.tools.watch import watch

    code = watch(args.duration, args.refresh, args.plain or not sys.stdout.isatty())
    if code:
        print("nao-coop: nothing received from the suite (is it running, on this ROS_DOMAIN_ID?)", file=sys.stderr)
    return code


def _up(args: argparse.Namespace) -> int:
    import os
    import pathlib

    from nao_coop_dynamics.tools.launch_file import LaunchFileError, parse_overrides, read_launch
    from nao_coop_dynamics.tools.launcher import LaunchError
    from nao_coop_dynamics.tools.up import default_launch_file, package_share, up
    from nao_coop_kinematics.cli.robot_options import nodes_robot
    from nao_coop_kinematics.cli.support import UsageError

    prefix_path = os.environ.get("AMENT_PREFIX_PATH", "")
    try:
        path = pathlib.Path(args.launch) if args.launch else default_launch_file(prefix_path)
        try:
            text = path.read_text()
        except OSError as error:
            raise UsageError(f"--launch {path}: {error.strerror or error}") from None
        overrides = parse_overrides(args.arguments)
        robot = nodes_robot(args, "up") if getattr(args, "robot", None) is not None else None
        if robot is not None:  # --robot R: the launch file's robot argument
            if overrides.get("robot", robot) != robot:
                raise UsageError(f"--robot {args.robot} and robot:={overrides['robot']}: give one")
            overrides["robot"] = robot or "nao_t14"
        plan = read_launch(text, overrides, os.environ, package_share(prefix_path), path.name)
        if args.show_args:
            for arg in plan.args:
                print(f"{arg.name}:={plan.values[arg.name]}  {arg.description}")
            return 0
        return up(plan, prefix_path)
    except (LaunchFileError, LaunchError) as error:
        raise UsageError(str(error)) from None


def register(subparsers) -> None:
    """Add the ``run``, ``set-scheme``, ``watch`` and ``up`` commands."""
    from nao_coop_dynamics.tools.set_scheme import STRICTNESS
    from nao_coop_kinematics.cli.support import number

    seconds = number(1e-3, 3600.0, what="seconds")
    run = subparsers.add_parser("run", help="start a node as 'ros2 run PKG EXECUTABLE' does")
    run.add_argument("package", metavar="PKG", help="the package: nao_coop_kinematics or nao_coop_dynamics")
    run.add_argument("executable", metavar="EXECUTABLE", help="the node's executable, e.g. controller")
    run.add_argument("args", nargs=argparse.REMAINDER, help="passed on, e.g. --ros-args -p name:=value")
    run.set_defaults(run=_run)

    set_scheme = subparsers.add_parser("set-scheme", help="switch the running suite's actuation scheme")
    set_scheme.add_argument(
        "scheme", help="a mask (10100-10001), a Table 2 number or joint names (--robot R: R's masks or joint names)"
    )
    set_scheme.add_argument(
        "--strictness",
        choices=list(STRICTNESS),
        default="default",
        help="strict: any failed check refuses; best-effort: the checks only warn",
    )
    set_scheme.add_argument("--at-rest", action="store_true", help="wait until the reference is at rest")
    set_scheme.add_argument("--timeout", type=seconds, default=5.0, help="wait for the service this long [s]")
    set_scheme.add_argument(
        "--switch-timeout",
        type=number(0.0, 3600.0, what="seconds"),
        default=0.0,
        help="how long the manager waits for the driver [s] (0: its default)",
    )
    set_scheme.add_argument(
        "--service", default="scheme_manager/set_scheme", help="the manager's service (default %(default)s)"
    )
    set_scheme.set_defaults(run=_set_scheme, any_robot=True)

    watch = subparsers.add_parser("watch", help="the live suite in the terminal, refreshed in place")
    watch.add_argument("--duration", type=seconds, help="stop after this many seconds (default: Ctrl-C)")
    watch.add_argument("--refresh", type=seconds, default=0.25, help="seconds between redraws")
    watch.add_argument("--plain", action="store_true", help="print screens one after the other (no ANSI)")
    watch.set_defaults(run=_watch)

    up = subparsers.add_parser("up", help="the whole suite in one command (its launch file); Ctrl-C stops it all")
    up.add_argument(
        "arguments", nargs="*", metavar="NAME:=VALUE", help="launch arguments, e.g. engine:=exact (--robot R: robot:=R)"
    )
    up.add_argument("--launch", help="another launch file (default: nao_coop_dynamics' suite.launch.xml)")
    up.add_argument("--show-args", action="store_true", help="list the launch arguments and their values, then exit")
    up.set_defaults(run=_up, any_robot=True)


def main(argv: list[str] | None = None) -> int:
    """These commands alone: ``python -m nao_coop_dynamics.tools.commands set-scheme 41``."""
    from nao_coop_kinematics.cli.support import ArgumentParser, add_common_options, run

    parser = ArgumentParser(prog="nao-coop", description=__doc__)
    add_common_options(parser)
    register(parser.add_subparsers(dest="command", required=True, parser_class=ArgumentParser))
    return run(parser, argv)


if __name__ == "__main__":
    sys.exit(main())
