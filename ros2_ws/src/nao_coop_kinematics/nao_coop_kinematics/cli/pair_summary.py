"""``nao-coop summary --robot R``: a described robot as the method takes it: its chains, joints
with their limits, what is held, gravity in the base's frame, the object, the motors and the
mobility found."""

from __future__ import annotations

import json

import numpy as np

from nao_coop_kinematics.analysis.pair_census import mobility
from nao_coop_kinematics.model.arm_pair import ArmPair


def pair_summary(pair: ArmPair) -> dict:
    """The summary's record (the ``--format json`` output)."""
    d, moving = pair.description, mobility(pair)
    joints = []
    for j, name in enumerate(pair.joint_names):
        motor = d.motor(name)
        joints.append(
            {
                "name": name,
                "arm": "first" if j < pair.n_first else "second",
                "lower": float(pair.lower[j]),
                "upper": float(pair.upper[j]),
                "effort": float(pair.effort[j]),
                "velocity": float(pair.velocity[j]),
                "peak_torque": motor.peak_torque if motor else None,
                "nominal_torque": motor.nominal_torque if motor else None,
                "initial": float(pair.q_initial[j]),
            }
        )
    masses = [float(pair.bare.inertias[i].mass) for i in range(1, pair.bare.njoints)]
    return {
        "name": pair.name,
        "base": pair.reduced.base,
        "tips": list(pair.reduced.tips),
        "joints": joints,
        "held": dict(pair.reduced.held),
        "gravity": pair.model.gravity.linear.tolist(),
        "arms_mass": float(np.sum(masses)),
        "object": {"mass": d.object.mass, "com": d.object.com.tolist(), "inertia": d.object.inertia.tolist()},
        "length_scale": pair.length_scale,
        "mobility": moving.m,
        "rank_J_c": moving.rank,
        "placeholders": list(d.placeholders),
    }


def format_pair_summary(record: dict) -> str:
    lines = [
        f"{record['name']}: base {record['base']}, tips {record['tips'][0]} (first) and {record['tips'][1]} (second)",
        f"mobility {record['mobility']} (J_c of rank {record['rank_J_c']}); arms {record['arms_mass']:.3f} kg; "
        f"object {record['object']['mass']:g} kg; gravity {record['gravity']} m/s^2 in the base's frame",
        "",
        f"{'joint':28s} {'arm':6s} {'lower':>8s} {'upper':>8s} {'effort':>8s} {'velocity':>8s} {'peak':>6s}",
    ]
    for j in record["joints"]:
        peak = "-" if j["peak_torque"] is None else f"{j['peak_torque']:g}"
        lines.append(
            f"{j['name']:28s} {j['arm']:6s} {j['lower']:8.3f} {j['upper']:8.3f} {j['effort']:8.3g} "
            f"{j['velocity']:8.3g} {peak:>6s}"
        )
    if record["held"]:
        lines.append("\nheld: " + ", ".join(f"{k} = {v:g}" for k, v in record["held"].items()))
    for sentence in record["placeholders"]:
        lines.append(f"assumed: {sentence}")
    return "\n".join(lines) + "\n"


def run_summary(args, pair: ArmPair) -> int:
    record = pair_summary(pair)
    print(json.dumps(record, indent=2) if args.format == "json" else format_pair_summary(record), end="")
    if args.format == "json":
        print()
    return 0
