"""``nao-coop draw --q Q... --out FILE.png``: the arms at a configuration in three views.

Replaces the ``draw`` of the kinematics CLI: the same options, plus the run's object
(``--params-file``: grasp, box sides and mass; the box is drawn where that grasp puts it on
the right hand) and ``--scheme`` to colour the actuated joints.
"""
from __future__ import annotations

import argparse


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from .cli import UsageError, _angles, _closed_chain, _load, _scheme  # noqa: PLC2701 (the lead re-points these)
    from .draw import figure
    from .suite_io import load_suite_object

    config, model, table = _load(args)
    q = _angles(args.q, "--q", config, args.angles)
    grasp = _angles(args.grasp, "--grasp", config, args.angles)
    chain = _closed_chain(model, q, grasp)
    suite = load_suite_object(args.params_file)
    # the box sits on the right hand where the grasp (given, or q itself) puts it
    from .object_box import grasped_box

    box = grasped_box(model, q if grasp is None else grasp, suite.sides, suite.mass) if suite.mass > 0 else None
    scheme = _scheme(args.scheme, table, config) if args.scheme else None
    fig = figure(chain, np.asarray(q), args.title, config=config, box=box, scheme=scheme,
                 paper_number=table.number(scheme) if scheme is not None else None)
    try:
        fig.savefig(args.out, dpi=110)
    except OSError as error:
        raise UsageError(f"cannot write {args.out}: {error.strerror or error}") from None
    print(f"wrote {args.out}")
    return 0


def register(subparsers) -> None:
    """Add ``draw`` to the ``nao-coop`` subparsers."""
    sub = subparsers.add_parser("draw", help="a PNG of the arms at a configuration: front, side and top views")
    sub.add_argument("--out", required=True, help="PNG file to write")
    sub.add_argument("--title", default="")
    sub.add_argument("--q", nargs="+", required=True, metavar="Q", help="the 10 joint angles")
    sub.add_argument("--grasp", nargs="+", metavar="G",
                     help="the grasp configuration defining the object (default: q itself)")
    sub.add_argument("--angles", choices=["mdh", "nao"], default="mdh",
                     help="MDH angles of Table 1 (default) or NAO's joint angles")
    sub.add_argument("--scheme", help="colour the actuated joints of this scheme (mask, Table 2 number or names)")
    sub.add_argument("--params-file", help="suite parameters: the object's sides and mass (default: config/suite.yaml)")
    sub.set_defaults(run=run)
