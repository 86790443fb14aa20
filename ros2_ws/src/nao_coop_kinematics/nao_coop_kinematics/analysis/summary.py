"""A human-readable summary of the model (what ``nao-coop summary`` prints)."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.model.robot_config import RobotConfig


def model_summary(config: RobotConfig, model: pin.Model) -> dict:
    """The model as plain data: joints, limits, masses (JSON-friendly)."""
    joints = []
    for row, nao, motor in zip(config.mdh, config.nao_joints, config.motors):
        inertia = model.inertias[row.j]
        joints.append(
            {
                "j": row.j,
                "name": nao.name,
                "antecedent": row.antecedent,
                "mdh": {"gamma": row.gamma, "b": row.b, "alpha": row.alpha, "d": row.d, "r": row.r},
                "nao_sign": nao.nao_sign,
                "nao_offset": nao.nao_offset,
                "range_nao": [nao.lower, nao.upper],
                "range_mdh": [float(config.lower_mdh[row.j - 1]), float(config.upper_mdh[row.j - 1])],
                "peak_torque": motor.peak_torque_joint,
                "nominal_torque": motor.nominal_torque_joint,
                "speed_limit": motor.speed_limit_joint,
                "link_mass": float(inertia.mass),
                "link_com_mdh": np.asarray(inertia.lever).tolist(),
            }
        )
    return {
        "config": config.source,
        "inertia_source": config.inertia_source,
        "nao_description": config.nao_description_source,
        "gravity": config.gravity.tolist(),
        "nq": model.nq,
        "total_mass": float(sum(model.inertias[j].mass for j in range(1, model.njoints))),
        "joints": joints,
    }


def format_summary(summary: dict) -> str:
    lines = [
        "NAO T14 dual-arm model (Long, Khalil, Caro 2014)",
        f"  config          {summary['config']}",
        f"  inertia source  {summary['inertia_source']}",
        f"  NAO description {summary['nao_description']}",
        f"  gravity         {summary['gravity']} m/s^2 (frame 0)",
        f"  joints          {summary['nq']} revolute, arm mass {summary['total_mass']:.5f} kg",
        "",
        "   j  name            a(j)  alpha     d [m]    r [m]   q_nao = off + s*q   "
        "range NAO [rad]      peak [Nm] nom [Nm] speed [rad/s]  mass [kg]",
    ]
    for jt in summary["joints"]:
        mdh = jt["mdh"]
        lines.append(
            f"  {jt['j']:2d}  {jt['name']:15s} {jt['antecedent']:3d}  {mdh['alpha'] / math.pi:+5.2f}pi"
            f" {mdh['d']:+8.4f} {mdh['r']:+8.5f}   {jt['nao_offset']:+.4f} {jt['nao_sign']:+d}*q     "
            f"[{jt['range_nao'][0]:+.4f}, {jt['range_nao'][1]:+.4f}]  {jt['peak_torque']:7.3f}"
            f"  {jt['nominal_torque']:7.3f}  {jt['speed_limit']:9.3f}     {jt['link_mass']:.5f}"
        )
    return "\n".join(lines)
