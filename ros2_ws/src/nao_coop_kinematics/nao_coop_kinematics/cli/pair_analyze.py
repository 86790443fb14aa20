"""``nao-coop analyze --robot R --scheme S [--q Q...] [--grasp G...]``: a described robot's
status under one actuated set at one configuration (analysis/pair_status.py).

``--q`` is the N joint values in the description's order (rad), the initial configuration
when left out; ``--grasp`` the configuration that places the object (default: the
description's grasp). The closure residual says how far q is from closing that loop; the
analysis itself takes the object where q holds it, as the census does.
"""

from __future__ import annotations

import json
import sys

import numpy as np

from nao_coop_kinematics.analysis.pair_census import mobility
from nao_coop_kinematics.analysis.pair_status import PairStatus, pair_status
from nao_coop_kinematics.cli.robot_options import CLOSED_RESIDUAL, finite_or_none, pair_configuration
from nao_coop_kinematics.cli.support import UsageError
from nao_coop_kinematics.closure.pair_closure import PairClosure
from nao_coop_kinematics.model.arm_pair import ArmPair
from nao_coop_kinematics.schemes import joint_mask, parse_joint_set_text


def analysis_record(pair: ArmPair, q: np.ndarray, actuated: tuple[int, ...], status: PairStatus, residual: float):
    """The JSON record (docs/robots.md)."""
    return {
        "robot": pair.name,
        "joints": list(pair.joint_names),
        "q": q.tolist(),
        "mask": joint_mask(actuated, pair.n, pair.n_first),
        "actuated": [pair.joint_names[j] for j in actuated],
        "closure_residual": residual,
        "kind": status.kind,
        "dof": status.dof,
        "mobility": status.mobility,
        "rank_J_c": status.rank_j_c,
        "motion_type": status.motion_type,
        "parallel_margin": finite_or_none(status.parallel_margin),
        "serial_margin": finite_or_none(status.serial_margin),
        "free": status.free,
    }


def _words(record: dict) -> str:
    k, m = len(record["actuated"]), record["mobility"]
    motors = f"the {k} actuated joints ({', '.join(record['actuated'])})"
    if record["kind"] == "special":
        head = f"special: J_c has rank {record['rank_J_c']} here, not {len(record['joints']) - m}: the chain has "
        head += f"{record['dof']} degrees of freedom at this configuration, not {m}"
    elif record["kind"] == "parallel singularity":
        head = f"parallel singularity: {motors} do not fix the chain: {record['free']}"
    elif record["kind"] == "serial singularity":
        head = f"serial singularity: the object cannot move in some direction here, whatever the motors ({motors})"
    else:
        extra = f", {k - m} redundant" if k > m else ""
        head = f"regular: {motors} control the object's {m} degrees of freedom{extra}"
    rows = [
        ("scheme", f"{record['mask']}", f"{k} joints carry motors, the other {len(record['joints']) - k} follow"),
        ("closure residual", f"{record['closure_residual']:.3g}", "m, rad: how far q is from closing the loop"),
        ("degrees of freedom", f"{record['dof']}", f"of the closed chain here (generic: {m})"),
        ("object motion", record["motion_type"] or "-", "the kind of motion the grasps let the object make"),
        ("rank of J_c", f"{record['rank_J_c']}", "independent closure constraints"),
    ]
    for label, key, why in (
        (
            "margin: parallel",
            "parallel_margin",
            "smallest singular value of N_A: 0 when the motors leave a motion free",
        ),
        ("margin: serial", "serial_margin", "smallest singular value of J_obj N: 0 when the object loses a direction"),
    ):
        value = record[key]
        rows.append((label, "-" if value is None else f"{value:.3g}", why))
    return head + "\n\n" + "\n".join(f"{a:22s}{b:24s}{c}" for a, b, c in rows)


def run_pair_analyze(args, pair: ArmPair) -> int:
    """The command for ``pair`` (``args``: scheme, q, grasp, angles, format)."""
    if args.angles != "mdh":
        raise UsageError("--angles is the paper model's (MDH or NAO angles): a described robot takes its URDF's")
    actuated = parse_joint_set_text(args.scheme, pair.joint_names, pair.n_first)
    q = pair_configuration(pair, args.q, "--q")
    if q is None:
        q = pair.q_initial
        print(f"nao-coop: {pair.name}: at the initial configuration (no --q)", file=sys.stderr)
    grasp = pair_configuration(pair, args.grasp, "--grasp")
    m = mobility(pair).m
    if len(actuated) < m:
        raise UsageError(f"--scheme actuates {len(actuated)} joints: {pair.name} needs at least m = {m}")
    model = pair.model if grasp is None else pair.with_grasp(grasp)
    residual = float(np.linalg.norm(PairClosure(pair, model).error(q)))
    if residual > CLOSED_RESIDUAL:
        print(
            f"nao-coop: warning: q is {residual:.3g} m/rad from closing the loop of "
            f"{'the description' if grasp is None else '--grasp'}: the object is taken where q holds it",
            file=sys.stderr,
        )
    record = analysis_record(pair, q, actuated, pair_status(pair, q, actuated, m), residual)
    print(json.dumps(record, indent=1) if args.format == "json" else _words(record))
    return 0
