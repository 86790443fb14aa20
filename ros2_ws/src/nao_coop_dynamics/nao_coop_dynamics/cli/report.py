"""``nao-coop report RESULTS_DIR [MORE_DIR ...] --out report.html``: the study report page."""

from __future__ import annotations

import argparse


def run(args: argparse.Namespace) -> int:
    from nao_coop_dynamics.report.report import build_report
    from nao_coop_dynamics.report.report_io import ResultsError, load_paper_findings, load_results, write_report
    from nao_coop_kinematics.cli import UsageError

    try:
        paper = load_paper_findings(args.paper)
        results = load_results(args.results, paper)
        others = tuple(load_results(directory, paper) for directory in args.more)
        page = build_report(results, others)
        write_report(args.out, page)
    except ResultsError as error:
        raise UsageError(str(error)) from None
    print(f"wrote {args.out} ({len(page.encode()) / 1024:.0f} KiB, self-contained)")
    return 0


def register(subparsers) -> None:
    """Add the ``report`` command."""
    report = subparsers.add_parser("report", help="one self-contained HTML page of a study's results")
    report.add_argument("results", metavar="RESULTS_DIR", help="the --out directory of nao-coop study")
    report.add_argument(
        "more",
        metavar="MORE_DIR",
        nargs="*",
        help="more runs (other t_final, inertia source): their findings beside the first's",
    )
    report.add_argument("--out", required=True, help="HTML file to write")
    report.add_argument("--paper", help="the paper's findings (default: config/paper_study.yaml)")
    report.set_defaults(run=run)
