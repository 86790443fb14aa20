"""The variants of the power loss eta for a described pair: the paper's, and a Joule-weighted one.

- ``paper`` (the default, eq. 48): eta = integral of tau^T tau dt [N^2 m^2 s]; no motor data.
- ``joule``: eta_J = integral of sum_j w_j tau_j^2 dt, each joint weighted by its motor's Joule
  heat per squared joint torque, w_j = omega_0,j / (tau_stall,j n_j^2) (model/motor_heat.py
  derives it), so eta_J is the windings' heat in J. Where a joint's motor has no stall torque,
  no-load speed and gear ratio in the description, its weight is the URDF's velocity limit over
  its effort limit, the same ratio seen from the joint (omega_0 / n over tau_stall n), which
  such limits only approximate: the variant is then stated as relative.

Every output names the variant (:attr:`EtaVariant.text`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from nao_coop_kinematics.model.arm_pair import ArmPair

VARIANTS = ("paper", "joule")
PAPER_TEXT = "paper: integral of tau^T tau dt (eq. 48)"


@dataclass(frozen=True)
class EtaVariant:
    """name: one of VARIANTS; weights: w_j per joint (description order); text: for outputs."""

    name: str
    weights: np.ndarray
    text: str


def eta_variant(pair: ArmPair, name: str) -> EtaVariant:
    """The variant ``name`` for ``pair``.

    Raises:
        ValueError: an unknown variant, or a URDF limit that gives no weight (zero or missing).
    """
    if name == "paper":
        return EtaVariant(name, np.ones(pair.n), PAPER_TEXT)
    if name != "joule":
        raise ValueError(f"unknown eta variant {name!r}: expected one of {', '.join(VARIANTS)}")
    weights, from_limits = [], []
    for j, joint in enumerate(pair.joint_names):
        motor = pair.description.motor(joint)
        weight = motor.joule_weight if motor is not None else None
        if weight is None:
            if not (pair.velocity[j] > 0 and pair.effort[j] > 0):
                raise ValueError(f"{joint}: no motor data and no URDF velocity and effort limits for a Joule weight")
            weight = pair.velocity[j] / pair.effort[j]
            from_limits.append(joint)
        weights.append(weight)
    text = "joule: integral of sum_j w_j tau_j^2 dt, w_j = omega_0 / (tau_stall n^2) of each motor [J]"
    if from_limits:
        shared = "every joint" if len(from_limits) == pair.n else f"{len(from_limits)} of {pair.n} joints"
        text = (
            "joule (relative): integral of sum_j w_j tau_j^2 dt, w_j = the URDF's velocity over effort limit "
            f"for {shared} (no motor data): a ratio, not joules"
        )
    return EtaVariant(name, np.array(weights), text)


def eta_unit(variant: str) -> str:
    """eta's unit from its variant's text (model/eta_weights.py): J, relative, or eq. 48's."""
    if variant.endswith("[J]"):
        return "J"
    return "relative" if "relative" in variant else "N^2 m^2 s"
