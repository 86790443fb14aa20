"""``nao-coop draw --robot R [--q Q...] [--scheme S] --out FILE.png``: a described robot's arms
at a configuration in three views (viz/pair_draw.py).

``--q`` is the N joint values in the description's order (rad), the initial configuration when
left out; ``--scheme`` a mask of N_first + N_second digits or joint names. A configuration that
does not close the loop, or leaves the joint limits, is drawn anyway, with a warning: the
picture shows the second tip away from the grasp. ``--grasp``, ``--angles nao`` and
``--params-file`` are the paper model's, refused.
"""

from __future__ import annotations

import sys

import numpy as np

from nao_coop_kinematics.cli.draw import picture_path, write_picture
from nao_coop_kinematics.cli.robot_options import CLOSED_RESIDUAL, pair_configuration
from nao_coop_kinematics.cli.support import UsageError
from nao_coop_kinematics.closure.pair_closure import PairClosure
from nao_coop_kinematics.model.arm_pair import ArmPair
from nao_coop_kinematics.schemes import parse_joint_set_text


def run_pair_draw(args, pair: ArmPair) -> int:
    """Draw ``pair`` as ``args`` say (q, scheme, out, title; grasp, angles, params_file refused)."""
    from nao_coop_kinematics.viz.pair_draw import figure

    for given, option in (
        (args.grasp is not None, "--grasp"),
        (args.angles not in (None, "mdh"), "--angles nao"),
        (args.params_file is not None, "--params-file"),
    ):
        if given:
            raise UsageError(f"{option} is the paper model's: {pair.name} takes its description's grasp and object")
    out = picture_path(args.out)
    actuated = parse_joint_set_text(args.scheme, pair.joint_names, pair.n_first) if args.scheme else None
    q = pair_configuration(pair, args.q, "--q")  # the count, and warnings for the limits
    if q is None:
        q = pair.q_initial
        print(f"nao-coop: {pair.name}: drawn at its initial configuration (no --q)", file=sys.stderr)
    residual = float(np.linalg.norm(PairClosure(pair).error(q)))
    if residual > CLOSED_RESIDUAL:
        print(
            f"nao-coop: warning: --q does not close the loop (residual {residual:.3g} m/rad): "
            "drawn anyway, the second tip away from the grasp",
            file=sys.stderr,
        )
    write_picture(figure(pair, q, actuated, args.title), out)
    print(f"wrote {out}")
    return 0
