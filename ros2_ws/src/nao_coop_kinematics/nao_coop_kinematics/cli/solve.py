"""``nao-coop solve --scheme S --actuated a b c d``: the passive joints by closure, every
branch found (core: :mod:`..branches`)."""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np


def default_grasp_nao() -> list[float]:
    """The suite's grasp (``config/suite.yaml``, else the nodes' default; NAO's angles)."""
    from nao_coop_kinematics.runtime.params_file import load_suite_object

    return load_suite_object().grasp_nao.tolist()


def run(args: argparse.Namespace) -> int:
    from nao_coop_kinematics.analysis.branches import MIN_STARTS, solve_branches
    from nao_coop_kinematics.cli.robot_options import robot_pair
    from nao_coop_kinematics.cli.support import (
        UsageError,
        joint_values,
        load,
        parse_scheme,
        range_warnings,
        warn_ranges,
    )
    from nao_coop_kinematics.closure.closure import ClosedChain
    from nao_coop_kinematics.model.model import with_grasp

    if (pair := robot_pair(args)) is not None:
        from nao_coop_kinematics.cli.pair_solve import run_pair_solve

        return run_pair_solve(args, pair)
    config, model, table = load(args)
    scheme = parse_scheme(args.scheme, table, config)
    if args.starts < MIN_STARTS:
        raise UsageError(f"--starts must be at least {MIN_STARTS}")
    nao = args.angles == "nao"
    actuated = joint_values(args.actuated, 4, "--actuated")
    if args.grasp is None:
        grasp = config.from_nao(np.array(default_grasp_nao(), dtype=float))
    else:
        grasp = joint_values(args.grasp, 10, "--grasp")
        grasp = config.from_nao(grasp) if nao else grasp
    if nao:  # the actuated values replace the grasp's in NAO's angles, then back to MDH
        q_nao = config.to_nao(grasp)
        q_nao[scheme.actuated] = actuated
        q_act = config.from_nao(q_nao)
    else:
        q_act = grasp.copy()
        q_act[scheme.actuated] = actuated
    # the actuated joints alone: the others at the middle of their ranges
    middle = (config.lower_mdh + config.upper_mdh) / 2
    only_actuated = np.where(np.isin(np.arange(10), scheme.actuated), q_act, middle)
    for line in range_warnings(config, only_actuated, "--actuated"):
        print(f"nao-coop: {line}", file=sys.stderr)
    if args.grasp is not None:
        warn_ranges(config, grasp, "--grasp")
    chain = ClosedChain(with_grasp(model, grasp, None))
    branches = solve_branches(
        chain, scheme, q_act[scheme.actuated], grasp, config.lower_mdh, config.upper_mdh, count=args.starts
    )
    if args.format == "json":
        print(
            json.dumps(
                {
                    "scheme": scheme.mask,
                    "paper_number": table.number(scheme),
                    "grasp": grasp.tolist(),
                    "branches": [
                        {
                            "q": b.q.tolist(),
                            "residual": b.residual,
                            "margin": b.margin,
                            "nearest_singularity": b.nearest,
                            "in_range": b.in_range,
                        }
                        for b in branches
                    ],
                },
                indent=1,
            )
        )
    else:
        print(
            f"scheme no. {table.number(scheme)} ({scheme.mask}): joints {' '.join(map(str, scheme.joint_numbers))} "
            f"given; {len(branches)} closure branch{'es' if len(branches) != 1 else ''} from {args.starts} starts "
            f"(angles: {'NAO' if nao else 'MDH'}, rad; margin: 0 at a singularity; * actuated)"
        )
        q_all = [config.to_nao(b.q) if nao else b.q for b in branches]
        width = max([14] + [len(b.nearest) for b in branches]) + 2
        print(f"{'branch':20s}" + "".join(f"{k:>{width}d}" for k in range(1, len(branches) + 1)))
        for j, name in enumerate(config.joint_names):
            mark = "*" if j in scheme.actuated else " "
            print(f"{j + 1:2d} {name:16s}{mark}" + "".join(f"{q[j]:{width}.6f}" for q in q_all))
        for label, cells in (
            ("residual [m, rad]", [f"{b.residual:.2e}" for b in branches]),
            ("margin", [f"{b.margin:.3g}" for b in branches]),
            ("nearest", [b.nearest for b in branches]),
            ("in NAO's ranges", ["yes" if b.in_range else "no" for b in branches]),
        ):
            print(f"{label:20s}" + "".join(f"{c:>{width}s}" for c in cells))
    if not branches:
        print(
            "nao-coop: no closure branch found for these actuated joints (unreachable for this object?)",
            file=sys.stderr,
        )
        return 1
    return 0


def register(subparsers) -> None:
    """Add the ``solve`` command."""
    solve = subparsers.add_parser(
        "solve", help="the passive joints by closure, for given actuated joints: every branch"
    )
    solve.add_argument("--scheme", required=True, help="a mask, a Table 2 number or joint names")
    solve.add_argument(
        "--actuated",
        nargs="+",
        required=True,
        metavar="Q",
        help="the actuated joints' angles, rad, in increasing joint order (NAO: 4; a described robot: "
        "one per joint of --scheme)",
    )
    solve.add_argument(
        "--grasp",
        nargs="+",
        metavar="G",
        help="the 10 joint angles (rad) of the grasp that defines the object (default: config/suite.yaml's grasp)",
    )
    solve.add_argument(
        "--angles",
        choices=["mdh", "nao"],
        default="mdh",
        help="MDH angles of Table 1 (default) or NAO's joint angles, for input and table output",
    )
    solve.add_argument("--starts", type=int, default=32, help="deterministic starts (default 32, at least 32)")
    solve.add_argument("--format", choices=["table", "json"], default="table", help="a table (default) or JSON")
    solve.set_defaults(run=run, any_robot=True)
