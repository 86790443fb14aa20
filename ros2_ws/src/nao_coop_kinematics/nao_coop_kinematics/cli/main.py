"""The ``nao-coop`` kinematics commands: the model, the scheme census, analysis at a
configuration, the closure's branches, the reproduced Table 3, a picture, the URDF.

Angles on the command line are MDH angles (theta_j of Table 1, rad) unless
``--angles nao`` is given. Exit codes and the error path: :mod:`.support`.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import sys

from nao_coop_kinematics.analysis.census import census, sample_closed_configurations
from nao_coop_kinematics.analysis.fault_census import FaultCensus, fault_census, fault_records, format_faults
from nao_coop_kinematics.analysis.singularities import analyze
from nao_coop_kinematics.analysis.summary import format_summary, model_summary
from nao_coop_kinematics.cli import draw as draw_command
from nao_coop_kinematics.cli import solve as solve_command
from nao_coop_kinematics.cli import urdf as urdf_command
from nao_coop_kinematics.cli.pair_analyze import run_pair_analyze
from nao_coop_kinematics.cli.pair_schemes import run_schemes
from nao_coop_kinematics.cli.pair_singularities import run_singularities
from nao_coop_kinematics.cli.pair_summary import run_summary
from nao_coop_kinematics.cli.robot_options import add_robot_options, robot_pair
from nao_coop_kinematics.cli.support import (
    ArgumentParser,
    UsageError,
    add_common_options,
    add_configuration_options,
    closed_chain,
    description,
    load,
    number,
    parse_angles,
    parse_scheme,
    required_q,
    run,
    warn_ranges,
)
from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.model.config_io import load_robot_config
from nao_coop_kinematics.model.model import build_model, with_grasp
from nao_coop_kinematics.schemes import N_ACTUATED, SchemeTable, all_schemes


# ------------------------------------------------------------------ commands
def _cmd_summary(args) -> int:
    if (pair := robot_pair(args)) is not None:
        return run_summary(args, pair)
    config = load_robot_config(args.config, inertia_source=args.inertia_source)
    summary = model_summary(config, build_model(config))
    print(json.dumps(summary, indent=2) if args.format == "json" else format_summary(summary))
    return 0


def scheme_records(config, model, table: SchemeTable, samples: int, seed: int, distinct: bool) -> list[dict]:
    schemes = table.distinct() if distinct else all_schemes()
    configurations = sample_closed_configurations(model, config.lower_mdh, config.upper_mdh, samples, seed)
    verdicts = {v.scheme: v for v in census(configurations, all_schemes())}
    records = []
    for scheme in schemes:
        verdict = verdicts[scheme]
        records.append(
            {
                "mask": scheme.mask,
                "actuated": scheme.joint_numbers,
                "paper_number": table.number(scheme),
                "mirror_mask": scheme.mirror().mask,
                "self_symmetric": scheme.self_symmetric,
                "admissible": verdict.admissible,
                "reason": verdict.reason,
                "cooperative": scheme.cooperative,
                "min_sigma": verdict.max_min_sigma_dep,
                "min_sigma_wrench": verdict.max_min_sigma_wrench,
            }
        )
    return records


def census_totals(records: list[dict], samples: int) -> dict:
    admissible = [r for r in records if r["admissible"]]
    return {
        "schemes": len(records),
        "admissible": len(admissible),
        "inadmissible": len(records) - len(admissible),
        "cooperative_admissible": sum(r["cooperative"] for r in admissible),
        "samples": samples,
        "reasons": {
            reason: sum(r["reason"] == reason for r in records)
            for reason in sorted({r["reason"] for r in records if r["reason"]})
        },
    }


def fault_scheme_census(config, model, table: SchemeTable, samples: int, seed: int) -> FaultCensus:
    """Every single and every paired motor loss over the census of ``schemes`` (same samples, same verdicts)."""
    records = scheme_records(config, model, table, samples, seed, distinct=False)
    admissible = [[j - 1 for j in r["actuated"]] for r in records if r["admissible"]]
    return fault_census(admissible, len(config.joint_names), N_ACTUATED)


def _print_faults(args, config, model, table) -> int:
    if args.actuated != N_ACTUATED or args.distinct:
        raise UsageError(
            f"--faults counts the {N_ACTUATED}-motor schemes of all {len(all_schemes())} and every larger set: "
            "leave out --actuated and --distinct"
        )
    faults = fault_scheme_census(config, model, table, args.samples, args.seed)
    records = fault_records(faults, config.joint_names)
    if args.format == "json":
        print(json.dumps(records, indent=1))
    elif args.format == "csv":
        out = io.StringIO()
        writer = csv.DictWriter(out, fieldnames=list(records[0]))
        writer.writeheader()
        for record in records:
            writer.writerow({**record, "lost": " ".join(record["lost"])})
        print(out.getvalue(), end="")
    else:
        print(format_faults(faults, config.joint_names), end="")
        print(f"\nChecked over {args.samples} random closed configurations (seed {args.seed}).")
    return 0


def _cmd_schemes(args) -> int:
    if (pair := robot_pair(args)) is not None:
        return run_schemes(args, pair)
    config, model, table = load(args)
    if args.actuated is None:
        args.actuated = N_ACTUATED
    elif not N_ACTUATED <= args.actuated <= len(config.joint_names):
        raise UsageError(f"--actuated: {args.actuated} is outside [{N_ACTUATED}, {len(config.joint_names)}] for NAO")
    if args.faults:
        return _print_faults(args, config, model, table)
    if args.actuated != 4:
        from nao_coop_kinematics.cli.actuation import actuated_scheme_records, format_actuated

        if args.distinct:
            raise UsageError("--distinct is Table 2's numbering, for --actuated 4 only")
        records = actuated_scheme_records(config, model, args.actuated, args.samples, args.seed)
        print(format_actuated(records, args.format, args.actuated, args.samples, args.seed), end="")
        return 0
    records = scheme_records(config, model, table, args.samples, args.seed, args.distinct)
    if args.format == "json":
        print(json.dumps(records, indent=1))
        return 0
    if args.format == "csv":
        out = io.StringIO()
        writer = csv.DictWriter(out, fieldnames=list(records[0]))
        writer.writeheader()
        for record in records:
            writer.writerow({**record, "actuated": " ".join(map(str, record["actuated"]))})
        print(out.getvalue(), end="")
        return 0
    print(f"{'no.':>4}  mask         actuated       adm  coop  min_sigma  reason")
    for r in records:
        print(
            f"{r['paper_number']:4d}  {r['mask']}  {str(r['actuated']):13s}  "
            f"{'yes' if r['admissible'] else 'no ':3s}  "
            f"{'yes' if r['cooperative'] else 'no ':4s}  {r['min_sigma']:9.3g}  {r['reason'] or ''}"
        )
    totals = census_totals(records, args.samples)
    print(
        f"\n{totals['schemes']} schemes{' (one per mirror pair, Table 2)' if args.distinct else ''}: "
        f"{totals['admissible']} admissible, {totals['inadmissible']} inadmissible "
        f"({', '.join(f'{n} {k}' for k, n in totals['reasons'].items())}); "
        f"{totals['cooperative_admissible']} admissible and cooperative; "
        f"checked over {args.samples} random closed configurations (seed {args.seed})"
    )
    return 0


def status_record(status) -> dict:
    return {
        "scheme": status.scheme,
        "kind": status.kind,
        "dof": status.dof,
        "motion_type": status.motion_type,
        "rank_J_s": status.rank_J_s,
        "rank_global_wrenches": status.rank_global_wrenches,
        "min_sigma_dep": status.min_sigma_dep,
        "condition_dep": status.condition_dep,
        "rank_J_act": status.rank_J_act,
        "J_act_by_least_squares": status.J_act_by_least_squares,
        "rank_G_p": status.rank_G_p,
        "Jp_NGp": status.Jp_NGp,
        "serial_singular_arms": status.serial_singular_arms,
        "constraint_singular": status.constraint_singular,
    }


def _cmd_analyze(args) -> int:
    if (pair := robot_pair(args)) is not None:
        return run_pair_analyze(args, pair)
    required_q(args)
    config, model, table = load(args)
    q = parse_angles(args.q, "--q", config, args.angles)
    grasp = parse_angles(args.grasp, "--grasp", config, args.angles)
    scheme = parse_scheme(args.scheme, table, config)
    warn_ranges(config, q, "--q")
    chain = closed_chain(model, q, grasp)
    record = {
        "mask": scheme.mask,
        "paper_number": table.number(scheme),
        "closure_residual": chain.residual(q),
        **status_record(analyze(chain, q, scheme)),
    }
    from nao_coop_kinematics.analysis.margins import singularity_margins
    from nao_coop_kinematics.analysis.verdict import format_analysis

    margins = singularity_margins(chain, q, scheme)
    if args.format == "json":
        print(json.dumps(record, indent=1, default=lambda x: None if isinstance(x, float) and math.isinf(x) else x))
    else:
        print(format_analysis({**record, "actuated": scheme.joint_numbers}, margins))
    return 0


def table3_records(config, model, table) -> list[dict]:
    from nao_coop_kinematics.analysis.table3 import ROWS, row_configuration

    records = []
    for row in ROWS:
        q = row_configuration(row, config)
        scheme = table.printed[row.paper_number]
        chain = ClosedChain(with_grasp(model, q, None))
        status = analyze(chain, q, scheme)
        records.append(
            {
                "name": row.name,
                "condition": row.condition,
                "paper_number": row.paper_number,
                "mask": scheme.mask,
                "q": q.tolist(),
                "rank_J_act": status.rank_J_act,
                "rank_G_p": status.rank_G_p,
                "Jp_NGp": status.Jp_NGp,
                "J_act_by_least_squares": status.J_act_by_least_squares,
                "kind": status.kind,
                "motion_type": status.motion_type,
                "paper": {
                    "rank_J_act": row.paper_rank_J_act,
                    "rank_G_p": row.paper_rank_G_p,
                    "Jp_NGp": row.paper_Jp_NGp,
                },
                "agrees_with_paper": (status.rank_J_act, status.rank_G_p, status.Jp_NGp)
                == (row.paper_rank_J_act, row.paper_rank_G_p, row.paper_Jp_NGp),
            }
        )
    return records


def _cmd_singularities(args) -> int:
    if (pair := robot_pair(args)) is not None:
        return run_singularities(args, pair)
    if any(getattr(args, k) is not None for k in ("samples", "seed", "threshold")):
        raise UsageError("--samples, --seed and --threshold are for a described robot (--robot): Table 3 is NAO's")
    config, model, table = load(args)
    records = table3_records(config, model, table)
    if args.format == "json":
        print(json.dumps(records, indent=1))
        return 0
    print(f"{'name':24s} {'no.':>3}  mask         rank(J_act) rank(G_p) JpN(Gp)   paper      kind")
    for r in records:
        p = r["paper"]
        mark = "" if r["agrees_with_paper"] else "  <- differs"
        print(
            f"{r['name']:24s} {r['paper_number']:3d}  {r['mask']}  {r['rank_J_act']:^11d} {r['rank_G_p']:^9d} "
            f"{r['Jp_NGp']:^7s}  {p['rank_J_act']} {p['rank_G_p']} {p['Jp_NGp']:4s}  {r['kind']}{mark}"
        )
    agree = sum(r["agrees_with_paper"] for r in records)
    print(f"\n{agree} of {len(records)} rows agree with the paper's Table 3 (conditions: see docs/kinematics.md)")
    return 0


def new_parser(docstring: str = __doc__) -> tuple[ArgumentParser, argparse.Action]:
    """The ``nao-coop`` parser with the common options, and its (empty) set of commands.

    Args:
        docstring: the module docstring whose first paragraph is the description.

    Returns:
        The parser and its commands (``add_parser``).
    """
    parser = ArgumentParser(
        prog="nao-coop",
        description=description(docstring),
        epilog="The global options (--config, --inertia-source, --debug...) go before the command or after it. "
        "Angles are in rad, MDH angles unless --angles nao.",
    )
    add_common_options(parser)
    add_robot_options(parser)
    return parser, parser.add_subparsers(dest="command", required=True, parser_class=ArgumentParser)


def add_commands(commands) -> None:
    """The kinematics commands: summary, schemes, analyze, draw, urdf, singularities."""
    summary = commands.add_parser("summary", help="print the model: joints, limits, masses")
    summary.add_argument("--format", choices=["table", "json"], default="table", help="a table (default) or JSON")
    summary.set_defaults(run=_cmd_summary, any_robot=True)

    schemes = commands.add_parser("schemes", help="the census of the 210 (or 110 distinct) schemes")
    schemes.add_argument("--distinct", action="store_true", help="the 110 of Table 2, in its order")
    schemes.add_argument(
        "--format", choices=["table", "json", "csv"], default="table", help="a table (default), JSON or CSV"
    )
    schemes.add_argument(
        "--samples",
        type=number(1, 100_000, integer=True, what="samples"),
        default=100,
        help="random closed configurations (default 100, at most 100000)",
    )
    schemes.add_argument(
        "--seed",
        type=number(0, 2**32 - 1, integer=True, what="seed"),
        default=0,
        help="seed of the random configurations (default 0)",
    )
    schemes.add_argument(
        "--actuated",
        type=number(1, 16, integer=True, what="motors"),
        metavar="K",
        help="number of motors, from the mobility m (the schemes; NAO: 4, Table 2's) to the joints N "
        "(NAO: 10); default m",
    )
    schemes.add_argument(
        "--faults",
        action="store_true",
        help="which motor losses the schemes survive: per lost joint and per lost pair, the admissible "
        f"{N_ACTUATED}-motor schemes left and the sets of more motors still admissible without them "
        "(counts of schemes and of sets)",
    )
    schemes.set_defaults(run=_cmd_schemes, any_robot=True)

    analyze_ = commands.add_parser("analyze", help="status of a scheme at a configuration")
    analyze_.add_argument("--scheme", required=True, help="a mask, a Table 2 number or joint names")
    analyze_.add_argument("--format", choices=["table", "json"], default="table", help="in words (default) or JSON")
    add_configuration_options(analyze_, any_robot=True)
    analyze_.set_defaults(run=_cmd_analyze, any_robot=True)

    draw_command.register(commands)
    urdf_command.register(commands)
    solve_command.register(commands)

    singularities = commands.add_parser(
        "singularities", help="the reproduced Table 3; a described robot's singularities over its workspace"
    )
    singularities.add_argument("--format", choices=["table", "json"], default="table", help="a table (default) or JSON")
    singularities.add_argument(
        "--samples",
        type=number(1, 100_000, integer=True, what="samples"),
        help="a described robot's random configurations (default 100)",
    )
    singularities.add_argument(
        "--seed", type=number(0, 2**32 - 1, integer=True, what="seed"), help="their seed (default 1)"
    )
    singularities.add_argument(
        "--threshold",
        type=number(1e-12, 1.0, what="threshold"),
        help="a margin below this counts as near a singularity (default 0.01)",
    )
    singularities.set_defaults(run=_cmd_singularities, any_robot=True)


def build_parser() -> argparse.ArgumentParser:
    """The kinematics commands alone (``python -m nao_coop_kinematics.cli.main``)."""
    parser, commands = new_parser()
    add_commands(commands)
    return parser


def main(argv: list[str] | None = None) -> int:
    return run(build_parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
