"""``nao-coop solve --robot R --scheme S --actuated Q...``: a described robot's passive joints by
closure for given actuated joints, every branch found (core: analysis/pair_branches.py)."""

from __future__ import annotations

import json
import sys

from nao_coop_kinematics.analysis.pair_branches import MIN_STARTS, pair_branches
from nao_coop_kinematics.analysis.pair_census import mobility
from nao_coop_kinematics.cli.robot_options import finite_or_none, warn_outside_limits
from nao_coop_kinematics.cli.support import UsageError, joint_values
from nao_coop_kinematics.model.arm_pair import ArmPair
from nao_coop_kinematics.schemes import joint_mask, parse_joint_set_text


def run_pair_solve(args, pair: ArmPair) -> int:
    """The command for ``pair`` (``args``: scheme, actuated, grasp, angles, starts, format)."""
    if args.grasp is not None or args.angles != "mdh":
        raise UsageError("--grasp and --angles are the paper model's: a described robot holds its described object")
    if args.starts < MIN_STARTS:
        raise UsageError(f"--starts must be at least {MIN_STARTS}")
    actuated = parse_joint_set_text(args.scheme, pair.joint_names, pair.n_first)
    values = joint_values(args.actuated, len(actuated), "--actuated")
    warn_outside_limits(pair, actuated, values, "--actuated")
    m = mobility(pair).m
    if len(actuated) != m:  # fewer leave the chain free, more over-determine the closure
        raise UsageError(f"--scheme actuates {len(actuated)} joints: solve takes exactly m = {m} for {pair.name}")
    branches = pair_branches(pair, actuated, values, m, count=args.starts)
    mask = joint_mask(actuated, pair.n, pair.n_first)
    if args.format == "json":
        records = [
            {
                "q": b.q.tolist(),
                "residual": b.residual,
                "kind": b.status.kind,
                "parallel_margin": finite_or_none(b.status.parallel_margin),
                "serial_margin": finite_or_none(b.status.serial_margin),
                "in_range": b.in_range,
            }
            for b in branches
        ]
        names = [pair.joint_names[j] for j in actuated]
        print(
            json.dumps(
                {
                    "robot": pair.name,
                    "joints": list(pair.joint_names),
                    "scheme": mask,
                    "actuated": names,
                    "branches": records,
                },
                indent=1,
            )
        )
    else:
        print(
            f"{pair.name}, {mask}: {len(actuated)} joints given; {len(branches)} closure "
            f"branch{'es' if len(branches) != 1 else ''} from {args.starts} starts (rad; margin: 0 at a "
            "singularity; * actuated)"
        )
        width = max([12] + [len(b.status.kind) for b in branches]) + 2
        name_width = max(len(n) for n in pair.joint_names) + 2
        print(f"{'branch':{name_width + 1}s}" + "".join(f"{k:>{width}d}" for k in range(1, len(branches) + 1)))
        for j, name in enumerate(pair.joint_names):
            mark = "*" if j in actuated else " "
            print(f"{name:{name_width}s}{mark}" + "".join(f"{b.q[j]:{width}.6f}" for b in branches))
        for label, cells in (
            ("residual", [f"{b.residual:.2e}" for b in branches]),
            ("margin", [f"{b.status.margin:.3g}" for b in branches]),
            ("kind", [b.status.kind.split()[0] for b in branches]),
            ("in limits", ["yes" if b.in_range else "no" for b in branches]),
        ):
            print(f"{label:{name_width + 1}s}" + "".join(f"{c:>{width}s}" for c in cells))
    if not branches:
        print(
            "nao-coop: no closure branch found for these actuated joints (out of reach for this object?)",
            file=sys.stderr,
        )
        return 1
    return 0
