"""Plain-language reading of ``nao-coop analyze``: a verdict first, then each figure with its
unit and a line saying what it means. Pure: the analysis record and margins in, text out.
"""

from __future__ import annotations

import math

from nao_coop_kinematics.analysis.margins import nearest

# Below this margin the verdict says "near" (the kinematics node's default singularity_margin).
NEAR = 1e-2
# A margin below this is zero: the configuration is at that singularity.
AT = 1e-6

_KINDS = {
    "actuation": "actuation singularity: the actuated joints no longer fix the others",
    "serial": "serial singularity of the {arms} arm: it loses a direction of motion of its hand",
    "constraint": "constraint singularity: the two arms no longer hold the object rigidly",
}


def _joints(actuated: list[int]) -> str:
    return " ".join(map(str, actuated))


def verdict(record: dict, margins: dict[str, float], near: float = NEAR) -> str:
    """One sentence: regular or which singularity, and the nearest one with its margin.

    Args:
        record: the analysis record (``cli.status_record`` plus ``mask``, ``paper_number``,
            ``actuated``: the scheme's 1-based joint numbers).
        margins: :func:`margins.singularity_margins` at the same configuration.
        near: the margin below which the configuration is called near a singularity.

    Returns:
        The verdict, e.g. ``"regular: the 4 actuated joints (1 2 3 4) control the object's
        4 degrees of freedom; nearest singularity: serial right arm at margin 0.031"``; at a
        singularity, the kinds whose margin is zero instead of the nearest.
    """
    kind, margin = nearest(margins)
    joints = _joints(record["actuated"])
    if record["kind"] == "regular":
        head = "near a singularity" if margin < near else "regular"
        text = f"{head}: the 4 actuated joints ({joints}) control the object's {record['dof']} degrees of freedom"
    elif record["kind"] == "serial":
        text = _KINDS["serial"].format(arms=" and ".join(record["serial_singular_arms"]))
    else:
        text = _KINDS.get(record["kind"], record["kind"])
    if record["kind"] == "actuation" or record["Jp_NGp"] != "{}":
        text += (
            "; with the motors locked the object can still move (loss of stiffness)"
            if record["Jp_NGp"] == "!=0"
            else "; the passive joints can move without moving the object (inner motion)"
            if record["Jp_NGp"] == "=0"
            else ""
        )
    if record["kind"] != "regular":
        at = [k for k, m in margins.items() if m < AT] or [kind]
        return f"{text}; zero margin: {', '.join(at)}"
    return f"{text}; nearest singularity: {kind} at margin {margin:.2g} (0 at the singularity, about 1 far from it)"


def _number(value: float) -> str:
    return "inf" if isinstance(value, float) and math.isinf(value) else f"{value:.4g}"


def figures(record: dict, margins: dict[str, float]) -> list[tuple[str, str, str, str]]:
    """Each figure of the analysis, as (name, value, unit, meaning).

    Args:
        record: as for :func:`verdict`.
        margins: as for :func:`verdict`.

    Returns:
        The rows, in reading order; the unit is "" for pure numbers.
    """
    arms = record["serial_singular_arms"]
    rows = [
        (
            "scheme",
            f"no. {record['paper_number']}, {record['mask']}",
            "",
            f"joints {_joints(record['actuated'])} carry motors, the other 6 follow by closure",
        ),
        ("closure residual", f"{record['closure_residual']:.2e}", "m, rad", "how far q is from closing the loop"),
        ("degrees of freedom", str(record["dof"]), "", "of the closed chain (4 away from singularities)"),
        ("object motion", record["motion_type"] or "-", "", "the kind of motion the two grasps let the object make"),
        ("rank of J_s", str(record["rank_J_s"]), "of 6", "independent closure constraints"),
        (
            "smallest sigma of J_s,dep",
            _number(record["min_sigma_dep"]),
            "unit-free",
            "0: the actuated joints do not fix the passive ones",
        ),
        (
            "condition of J_s,dep",
            _number(record["condition_dep"]),
            "unit-free",
            "how much errors in the actuated joints are amplified in the passive ones",
        ),
        (
            "rank of J_act",
            str(record["rank_J_act"]),
            "of 4",
            "object directions the motors control"
            + (" (by least squares: J_s,dep singular)" if record["J_act_by_least_squares"] else ""),
        ),
        ("rank of G_p", str(record["rank_G_p"]), "of 5", "the paper's passive-joint matrix (Table 3)"),
        (
            "J_p N(G_p)",
            record["Jp_NGp"],
            "",
            {
                "{}": "no passive motion with the motors locked",
                "=0": "passive joints can move, the object stays still",
                "!=0": "the object can move with the motors locked",
            }.get(record["Jp_NGp"], ""),
        ),
        (
            "rank of the wrench system",
            str(record["rank_global_wrenches"]),
            "of 6",
            "6: the motors and grasps together resist any wrench on the object",
        ),
        ("arms at a serial singularity", ", ".join(arms) if arms else "none", "", "an arm that lost a hand direction"),
        (
            "constraint singular",
            "yes" if record["constraint_singular"] else "no",
            "",
            "the arms' constraint wrenches degenerate",
        ),
    ]
    rows += [
        (f"margin: {kind}", f"{value:.3g}", "unit-free", "distance to that singularity (0 at it)")
        for kind, value in margins.items()
    ]
    return rows


def format_analysis(record: dict, margins: dict[str, float]) -> str:
    """The verdict, a blank line, then the figures as aligned columns."""
    rows = figures(record, margins)
    width = [max(len(r[i]) for r in rows) for i in range(3)]
    lines = [verdict(record, margins), ""]
    lines += [
        f"{name:{width[0]}}  {value:{width[1]}}  {unit:{width[2]}}  {meaning}" for name, value, unit, meaning in rows
    ]
    return "\n".join(lines)
