"""``nao-coop draw --q Q... --out FILE.png``: the arms at a configuration in three views.

The options of the configuration (``--q``, ``--grasp``, ``--angles``), plus the run's object
(``--params-file``: grasp, box sides and mass; the box is drawn where that grasp puts it on
the right hand) and ``--scheme`` to colour the actuated joints. A described robot
(``--robot``, or a quick look) is drawn by :mod:`.pair_draw`.
"""

from __future__ import annotations

import argparse
import pathlib

from nao_coop_kinematics.cli.robot_options import robot_pair
from nao_coop_kinematics.cli.support import (
    UsageError,
    add_configuration_options,
    closed_chain,
    load,
    parse_angles,
    parse_scheme,
    required_q,
    warn_ranges,
)

PICTURE_FORMATS = (".png", ".pdf", ".svg", ".jpg", ".jpeg")


def picture_path(text: str) -> pathlib.Path:
    """The file a picture goes to: an existing directory or an unknown extension is bad input."""
    path = pathlib.Path(text)
    if path.is_dir():
        raise UsageError(f"--out {text} is a directory: give a file name such as {path / 'arms.png'}")
    if path.suffix.lower() not in PICTURE_FORMATS:
        raise UsageError(
            f"--out {text}: unsupported picture format {path.suffix or '(none)'!r}; "
            f"use one of {', '.join(PICTURE_FORMATS)}"
        )
    return path


def write_picture(fig, out: pathlib.Path) -> None:
    """Save ``fig`` to ``out`` (its format from the suffix) and close it; a file that cannot be
    written is bad input."""
    import matplotlib.pyplot as plt

    try:
        fig.savefig(out, dpi=110)
    except OSError as error:
        raise UsageError(f"cannot write {out}: {error.strerror or error}") from None
    finally:
        plt.close(fig)


def run(args: argparse.Namespace) -> int:
    """Draw the configuration of ``args`` into ``args.out``."""
    if (pair := robot_pair(args)) is not None:
        from nao_coop_kinematics.cli.pair_draw import run_pair_draw  # it imports this module

        return run_pair_draw(args, pair)
    required_q(args)
    from nao_coop_kinematics.model.object_box import grasped_box
    from nao_coop_kinematics.runtime.params_file import load_suite_object
    from nao_coop_kinematics.viz.draw import figure

    config, model, table = load(args)
    q = parse_angles(args.q, "--q", config, args.angles)
    grasp = parse_angles(args.grasp, "--grasp", config, args.angles)
    warn_ranges(config, q, "--q")
    out = picture_path(args.out)
    chain = closed_chain(model, q, grasp)
    suite = load_suite_object(args.params_file)
    # the box sits on the right hand where the grasp (given, or q itself) puts it
    box = grasped_box(model, q if grasp is None else grasp, suite.sides, suite.mass) if suite.mass > 0 else None
    scheme = parse_scheme(args.scheme, table, config) if args.scheme else None
    fig = figure(
        chain,
        q,
        args.title,
        config=config,
        box=box,
        scheme=scheme,
        paper_number=table.number(scheme) if scheme is not None else None,
    )
    write_picture(fig, out)
    print(f"wrote {out}")
    return 0


def register(subparsers) -> None:
    """Add ``draw`` to the ``nao-coop`` subparsers."""
    sub = subparsers.add_parser("draw", help="a picture of the arms at a configuration: front, side and top views")
    sub.add_argument("--out", required=True, help=f"picture file to write ({', '.join(PICTURE_FORMATS)})")
    sub.add_argument("--title", default="", help="a title above the views (default: none)")
    add_configuration_options(sub, any_robot=True)
    sub.add_argument(
        "--scheme",
        help="colour the actuated joints of this scheme (mask, Table 2 number or names; "
        "a described robot: a mask of N_first + N_second digits or joint names)",
    )
    sub.add_argument("--params-file", help="suite parameters: the object's sides and mass (default: config/suite.yaml)")
    sub.set_defaults(run=run, any_robot=True)
