"""``nao-coop trajectory --robot R --scheme S --seed N``: one trajectory of a described robot,
exported for independent checks (docs/robots.md, "The trajectory contract").

The record names everything needed to recompute it: the robot's source (absolute paths, the
held joints), the joints in order, the scheme by joint names, the object (its frame a link
name: the first tip; mass, centre of mass and inertia about it in that link's frame), gravity
in the base's frame, and the samples (t, q, qd, qdd, tau, in the order of ``joints``). The
study mode is named: ``per-scheme paths`` (each scheme's actuated joints on their own quintic).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from nao_coop_dynamics.model.eta_weights import eta_variant
from nao_coop_dynamics.model.objects import box_inertia
from nao_coop_dynamics.study.pair_trajectory import evaluate, pair_case
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.cli.support import UsageError
from nao_coop_kinematics.model.arm_pair import ArmPair
from nao_coop_kinematics.model.robot_description import CopiesSource
from nao_coop_kinematics.schemes import joint_mask, parse_joint_set_text

MODE = "per-scheme paths"
DEFAULT_SAMPLES = 200


def robot_record(pair: ArmPair) -> dict:
    """The robot's source as the contract gives it: absolute paths, the held joints."""
    source = pair.description.source
    if isinstance(source, CopiesSource):
        return {
            "arm_urdf": str(source.arm_urdf.resolve()),
            "tip": source.tip,
            "bases": [b.tolist() for b in source.bases],
        }
    urdf = str(source.urdf) if str(source.urdf).startswith("generated:") else str(source.urdf.resolve())
    return {"urdf": urdf, "base": source.base, "tips": list(source.tips), "held": dict(pair.reduced.held)}


def object_record(pair: ArmPair, mass: float, sides: np.ndarray, placement: pin.SE3) -> dict:
    """The box in the first tip link's frame (its placement is in the tip's joint frame)."""
    tip = pair.bare.frames[pair.tip_frames[0]]
    in_tip = tip.placement.actInv(placement)
    inertia = box_inertia(mass, np.asarray(sides))
    rotation = in_tip.rotation
    return {
        "frame": pair.reduced.tips[0],
        "mass": float(mass),
        "com": in_tip.translation.tolist(),
        "inertia": (rotation @ inertia @ rotation.T).tolist(),
        "sides": np.asarray(sides).tolist(),
    }


def pair_trajectory_record(
    pair: ArmPair, scheme_text: str, seed: int, t_final: float | None, samples: int | None, eta: str = "paper"
):
    """One trajectory of ``pair`` under the scheme ``scheme_text`` (a mask or joint names).

    Raises:
        UsageError: the scheme is not one of m joints, or inadmissible; the description has no
            ``study`` draws; the path failed.
    """
    draws = pair.description.study
    if draws is None:
        raise UsageError(f"{pair.name}: the description has no study: block (the draws of the random paths)")
    actuated = parse_joint_set_text(scheme_text, pair.joint_names, pair.n_first)
    census = pair_census(pair)
    m = census.mobility.m
    if len(actuated) < m:
        raise UsageError(f"scheme {scheme_text!r} actuates {len(actuated)} joints; {pair.name} needs m = {m}")
    admissible = [v.actuated for v in census.admissible]
    # a redundant set moves as its first admissible m-joint scheme; its k motors share the torques
    motion = actuated if len(actuated) == m else next((s for s in admissible if set(s) <= set(actuated)), None)
    if motion is None:
        raise UsageError(f"scheme {scheme_text!r} contains no admissible scheme of {m} joints")
    if motion not in admissible:
        reason = next(v.reason for v in census.verdicts if v.actuated == actuated)
        raise UsageError(f"scheme {scheme_text!r} is inadmissible: {reason}")
    rng = np.random.default_rng([seed, 0])
    case = pair_case(pair, admissible, draws, rng)
    t_final = draws.t_final if t_final is None else t_final
    variant = eta_variant(pair, eta)
    path = evaluate(pair, case, motion, t_final, samples or DEFAULT_SAMPLES, motors=actuated, weights=variant.weights)
    if path.status != "ok":
        raise UsageError(f"scheme {scheme_text!r} on seed {seed}: {path.status}")
    names = list(pair.joint_names)
    return {
        "robot": robot_record(pair),
        "name": pair.name,
        "joints": names,
        "scheme": {"actuated": [names[j] for j in actuated], "mask": joint_mask(actuated, pair.n, pair.n_first)},
        "motion": [names[j] for j in motion],  # the m joints on their quintic
        "distribution": "least power (min tau^T tau, no internal-wrench target)" if motion != actuated else None,
        "mode": MODE,
        "eta_variant": variant.text,
        "seed": seed,
        "t_final": t_final,
        "object": object_record(pair, case.mass, case.sides, case.placement),
        "gravity": pair.model.gravity.linear.tolist(),
        "eta": path.eta,
        "flags": sorted(path.flags),
        "samples": [
            {"t": float(t), "q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(), "tau": tau.tolist()}
            for t, q, qd, qdd, tau in zip(path.t, path.q, path.qd, path.qdd, path.tau)
        ],
    }
