"""``nao-coop report RESULTS_DIR [MORE_DIR ...] --out report.html``: the study report page.

RESULTS_DIR is NAO's study (``nao-coop study``: the paper's findings, more runs beside it) or a
described robot's (``nao-coop --robot R study``: report/pair_report.py), told apart by its
files; the robot is the study's, so ``--robot`` may only name it again.
"""

from __future__ import annotations

import argparse
import pathlib

from nao_coop_kinematics.cli.support import UsageError


def _refuse_quick_look(args: argparse.Namespace) -> None:
    from nao_coop_kinematics.cli.robot_options import quick_look

    if quick_look(args) is not None:
        raise UsageError("report: a quick look (--urdf or --arm-urdf) has no study; the robot is RESULTS_DIR's")


def _check_robot(args: argparse.Namespace, name: str) -> None:
    """``--robot``, if given, names the study's robot ``name``: by that name, or a description
    file (or shipped one) whose name it is.

    Raises:
        UsageError: another robot, or a quick look (which has no study to report).
    """
    from nao_coop_kinematics.model.robot_config import ConfigError
    from nao_coop_kinematics.model.robot_description import load_description

    _refuse_quick_look(args)
    robot = getattr(args, "robot", None)
    if robot in (None, name):
        return
    try:
        named = load_description(robot).name
    except ConfigError:  # no such description: certainly not the study's robot
        named = robot
    if named != name:
        raise UsageError(f"{args.results} is a study of {name}, not {robot} (--robot)")


def _pair_page(args: argparse.Namespace) -> str:
    from nao_coop_dynamics.report.pair_report import build_pair_report
    from nao_coop_dynamics.report.pair_report_io import load_pair_results

    results = load_pair_results(args.results)
    name = results.summary["name"]
    _check_robot(args, name)
    if args.more:
        raise UsageError(f"MORE_DIR is for NAO's runs side by side; {args.results} is a study of {name}: give it alone")
    if args.paper is not None:
        raise UsageError(f"--paper is NAO's (the paper's findings); {args.results} is a study of {name}")
    if getattr(args, "config", None) or getattr(args, "inertia_source", None):
        raise UsageError(f"--config and --inertia-source are the paper model's; {args.results} is a study of {name}")
    return build_pair_report(results)


def _nao_page(args: argparse.Namespace) -> str:
    from nao_coop_dynamics.report.pair_report_io import is_pair_study
    from nao_coop_dynamics.report.report import build_report
    from nao_coop_dynamics.report.report_io import load_paper_findings, load_results
    from nao_coop_kinematics.cli.robot_options import PAPER_ROBOT

    _refuse_quick_look(args)
    paper = load_paper_findings(args.paper)
    results = load_results(args.results, paper)
    robot = getattr(args, "robot", None)
    if robot not in (None, PAPER_ROBOT):  # no description is the paper's MDH model (nao_t14_urdf neither)
        raise UsageError(f"{args.results} is a study of {PAPER_ROBOT} (the paper's NAO model), not {robot} (--robot)")
    for directory in args.more:
        if is_pair_study(directory):
            raise UsageError(f"MORE_DIR {directory} is a described robot's study: NAO's runs only beside NAO's")
    others = tuple(load_results(directory, paper) for directory in args.more)
    return build_report(results, others)


def _is_pair(args: argparse.Namespace) -> bool:
    """Whether RESULTS_DIR is a described robot's study (else NAO's)."""
    from nao_coop_dynamics.report.pair_report_io import is_pair_study
    from nao_coop_kinematics.cli.robot_options import PAPER_ROBOT

    if is_pair_study(args.results):
        return True
    # neither study's files to tell by (no directory, an empty one): a described --robot says
    # which study was meant, so that the message names that study's files
    described = getattr(args, "robot", None) not in (None, PAPER_ROBOT)
    return described and not (pathlib.Path(args.results) / "bands.csv").is_file()


def run(args: argparse.Namespace) -> int:
    from nao_coop_dynamics.report.report_io import ResultsError, write_report

    try:
        page = _pair_page(args) if _is_pair(args) else _nao_page(args)
        write_report(args.out, page)
    except ResultsError as error:
        raise UsageError(str(error)) from None
    print(f"wrote {args.out} ({len(page.encode()) / 1024:.0f} KiB, self-contained)")
    return 0


def register(subparsers) -> None:
    """Add the ``report`` command."""
    report = subparsers.add_parser("report", help="one self-contained HTML page of a study's results")
    report.add_argument(
        "results",
        metavar="RESULTS_DIR",
        help="the --out directory of nao-coop study (NAO's, or a described robot's: nao-coop --robot R study)",
    )
    report.add_argument(
        "more",
        metavar="MORE_DIR",
        nargs="*",
        help="NAO's study only: more runs (other t_final, inertia source), their findings beside the first's",
    )
    report.add_argument("--out", required=True, help="HTML file to write")
    report.add_argument("--paper", help="NAO's study only: the paper's findings (default: config/paper_study.yaml)")
    # the robot is the study's: --robot may name it again (checked against RESULTS_DIR), no more
    report.set_defaults(run=run, any_robot=True)
