"""``nao-coop urdf [--params-file FILE] [--out FILE]``: the robot description as URDF.

The arms from ``config/nao_t14.yaml`` (or ``--config``) and the object of the params file
(the run's grasp, box sides and mass; default ``config/suite.yaml``); with ``--robot R``, the
described pair's reduced URDF and its object (model/pair_urdf.py). Written to ``--out`` or
printed.
"""

from __future__ import annotations

import argparse

from nao_coop_kinematics.cli.robot_options import robot_pair
from nao_coop_kinematics.cli.support import UsageError
from nao_coop_kinematics.model.config_io import load_robot_config
from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.model.pair_urdf import pair_urdf
from nao_coop_kinematics.model.urdf import robot_urdf
from nao_coop_kinematics.runtime.params_file import load_suite_object


def suite_urdf(params_file: str | None = None, config_file: str | None = None) -> str:
    """The URDF text for a params file (None: ``config/suite.yaml``) and a robot file (None: the default)."""
    config = load_robot_config(config_file)
    suite = load_suite_object(params_file, config)
    return robot_urdf(config, suite.box(config, build_model(config)))


def run(args: argparse.Namespace) -> int:
    """Print the URDF, or write it to ``args.out``."""
    pair = robot_pair(args)
    if pair is not None:
        if args.params_file is not None:
            raise UsageError("--params-file is the node suite's (NAO's object); a described robot's object is its own")
        text = pair_urdf(pair)
    else:
        text = suite_urdf(args.params_file, getattr(args, "config", None))
    if args.out is None:
        print(text, end="")
        return 0
    try:
        with open(args.out, "w") as stream:
            stream.write(text)
    except OSError as error:
        raise UsageError(f"cannot write {args.out}: {error.strerror or error}") from None
    print(f"wrote {args.out}")
    return 0


def register(subparsers) -> None:
    """Add the ``urdf`` command to the ``nao-coop`` subparsers."""
    parser = subparsers.add_parser("urdf", help="the robot description (URDF) of the arms and the grasped box")
    parser.add_argument("--params-file", help="suite parameters: grasp and object (default: config/suite.yaml)")
    parser.add_argument("--out", help="URDF file to write (default: standard output)")
    parser.set_defaults(run=run, any_robot=True)
