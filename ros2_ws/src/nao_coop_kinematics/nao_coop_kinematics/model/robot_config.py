"""The robot description, validated: MDH table, motors, NAO's description, Table 5.

:func:`parse_robot_config` turns the mapping read from ``config/nao_t14.yaml`` into a
:class:`RobotConfig` in SI units, or raises :class:`ConfigError` naming the file and
the key. It does no I/O (see :mod:`nao_coop_kinematics.model.config_io`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from nao_coop_kinematics.model.config_reader import ConfigError, ConfigReader

__all__ = ["ConfigError", "RobotConfig", "parse_robot_config"]  # ConfigError: where the callers have always found it

N_JOINTS = 10
ARM_JOINTS = 5
INERTIA_SOURCES = ("nao_urdf", "paper_literal")


@dataclass(frozen=True)
class MdhJoint:
    """One row of Table 1 (eq. 1), SI units; theta_j = q_j."""

    j: int
    antecedent: int
    gamma: float
    b: float
    alpha: float
    d: float
    r: float


@dataclass(frozen=True)
class Motor:
    """A row of Table 4 in SI, motor side, with the joint-side limits derived from it."""

    j: int
    no_load_speed: float  # rad/s, motor side
    stall_torque: float  # Nm, motor side
    nominal_torque: float  # Nm, motor side
    reduction: float
    rotor_inertia: float = 0.0  # kg m^2, motor side (not in Table 4: an assumption, see the config)

    @property
    def armature_joint(self) -> float:
        """Rotor inertia reflected through the gear: rotor inertia x reduction^2 [kg m^2]."""
        return self.rotor_inertia * self.reduction**2

    @property
    def peak_torque_joint(self) -> float:
        """Joint-side peak torque: stall torque x reduction [Nm]."""
        return self.stall_torque * self.reduction

    @property
    def nominal_torque_joint(self) -> float:
        """Joint-side nominal torque: nominal torque x reduction [Nm]."""
        return self.nominal_torque * self.reduction

    @property
    def speed_limit_joint(self) -> float:
        """Joint-side speed limit: no-load speed / reduction [rad/s]."""
        return self.no_load_speed / self.reduction


@dataclass(frozen=True)
class JointLosses:
    """Joint-side losses of a gear train: viscous damping [N m s/rad], dry friction [Nm]."""

    j: int
    damping: float
    friction_loss: float


@dataclass(frozen=True)
class NaoJoint:
    """A joint of NAO's description; angles in NAO's convention.

    ``q_nao = nao_offset + nao_sign * q_mdh``.
    """

    j: int
    name: str
    origin: np.ndarray  # (3,) in the parent link frame, m
    axis: np.ndarray  # (3,) unit, in the joint's own link frame
    lower: float
    upper: float
    velocity: float  # NAO's velocity limit, rad/s
    nao_sign: int
    nao_offset: float


@dataclass(frozen=True)
class LinkInertial:
    """Mass, centre of mass and inertia about the centre of mass, in NAO's link axes."""

    j: int
    name: str
    mass: float
    com: np.ndarray  # (3,)
    inertia_com: np.ndarray  # (3, 3)


@dataclass(frozen=True)
class Table5Column:
    """A column of Table 5 read as the paper labels it, in SI.

    ``first_moment`` is M*S_j and ``inertia_origin`` the inertia about the origin of
    MDH frame j (the Khalil convention).
    """

    link: int
    mass: float
    first_moment: np.ndarray  # (3,), kg m
    inertia_origin: np.ndarray  # (3, 3), kg m^2


def fixed_array(values) -> np.ndarray:
    """A read-only float array: computed once and shared by every caller (a write raises)."""
    out = np.array(values, dtype=float)
    out.flags.writeable = False
    return out


@dataclass(frozen=True)
class RobotConfig:
    source: str
    gravity: np.ndarray  # (3,) in frame 0
    mdh: tuple[MdhJoint, ...]  # 10 rows, joint j at index j-1
    motors: tuple[Motor, ...]  # 10, joint j at index j-1
    nao_joints: tuple[NaoJoint, ...]  # 10
    nao_links: tuple[LinkInertial, ...]  # 10
    table5: tuple[Table5Column, ...]  # 5
    inertia_source: str
    nao_description_source: str
    joint_losses: tuple[JointLosses, ...] = ()  # 10, joint j at index j-1

    @property
    def armature(self) -> np.ndarray:
        """Reflected rotor inertia per joint [kg m^2]."""
        return np.array([m.armature_joint for m in self.motors])

    @property
    def damping(self) -> np.ndarray:
        return np.array([loss.damping for loss in self.joint_losses])

    @property
    def friction_loss(self) -> np.ndarray:
        return np.array([loss.friction_loss for loss in self.joint_losses])

    @property
    def joint_names(self) -> list[str]:
        return [joint.name for joint in self.nao_joints]

    # computed once (read-only): the conversions below run at every control cycle
    @cached_property
    def nao_sign(self) -> np.ndarray:
        return fixed_array([joint.nao_sign for joint in self.nao_joints])

    @cached_property
    def nao_offset(self) -> np.ndarray:
        return fixed_array([joint.nao_offset for joint in self.nao_joints])

    def to_nao(self, q_mdh: np.ndarray) -> np.ndarray:
        """MDH angles (Table 1) -> NAO's joint angles."""
        return self.nao_offset + self.nao_sign * np.asarray(q_mdh, dtype=float)

    def from_nao(self, q_nao: np.ndarray) -> np.ndarray:
        """NAO's joint angles -> MDH angles (Table 1)."""
        return self.nao_sign * (np.asarray(q_nao, dtype=float) - self.nao_offset)

    def rate_to_nao(self, qd_mdh: np.ndarray) -> np.ndarray:
        """Rates, accelerations and torques change by the sign only."""
        return self.nao_sign * np.asarray(qd_mdh, dtype=float)

    rate_from_nao = rate_to_nao  # the sign is its own inverse

    @property
    def lower_mdh(self) -> np.ndarray:
        """NAO's joint ranges expressed in MDH angles (lower bounds)."""
        a = self.from_nao(np.array([jt.lower for jt in self.nao_joints]))
        b = self.from_nao(np.array([jt.upper for jt in self.nao_joints]))
        return np.minimum(a, b)

    @property
    def upper_mdh(self) -> np.ndarray:
        a = self.from_nao(np.array([jt.lower for jt in self.nao_joints]))
        b = self.from_nao(np.array([jt.upper for jt in self.nao_joints]))
        return np.maximum(a, b)

    @cached_property
    def peak_torque(self) -> np.ndarray:
        return fixed_array([m.peak_torque_joint for m in self.motors])

    @property
    def nominal_torque(self) -> np.ndarray:
        return np.array([m.nominal_torque_joint for m in self.motors])

    @property
    def speed_limit(self) -> np.ndarray:
        return np.array([m.speed_limit_joint for m in self.motors])


# ----------------------------------------------------------------------------- parsing


def _symmetric(six: np.ndarray) -> np.ndarray:
    """[xx, xy, xz, yy, yz, zz] -> 3x3 symmetric."""
    xx, xy, xz, yy, yz, zz = six
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


def _check_positive_definite(reader: ConfigReader, inertia: np.ndarray, where: str) -> None:
    eigenvalues = np.linalg.eigvalsh(inertia)
    if eigenvalues.min() <= 0.0:
        raise reader.fail(where, f"inertia is not positive definite (eigenvalues {eigenvalues})")


def parse_robot_config(data: Any, source: str, inertia_source: str | None = None) -> RobotConfig:
    """Validate the mapping of ``nao_t14.yaml`` and convert it to SI.

    ``inertia_source`` overrides the file's own ``inertia_source`` when given.
    Raises :class:`ConfigError` naming ``source`` and the offending key.
    """
    top = ConfigReader(source)
    if not isinstance(data, Mapping):
        raise top.fail("<top>", "expected a mapping at the top of the file")
    version = top.integer(top.get(data, "schema_version", ""), "schema_version")
    if version != 1:
        raise top.fail("schema_version", f"unsupported version {version} (this code reads 1)")

    chosen = inertia_source if inertia_source is not None else top.get(data, "inertia_source", "")
    if chosen not in INERTIA_SOURCES:
        raise top.fail("inertia_source", f"unknown option {chosen!r} (known: {', '.join(INERTIA_SOURCES)})")

    named_raw = top.get(data, "named_values", "")
    if not isinstance(named_raw, Mapping):
        raise top.fail("named_values", "expected a mapping")
    named = {str(k): top.number(v, f"named_values.{k}") for k, v in named_raw.items()}
    reader = ConfigReader(source, named)

    gravity = reader.vector(reader.get(data, "gravity", ""), 3, "gravity")

    # Table 1
    mdh_block = reader.get(data, "mdh", "")
    length = reader.unit_factor(mdh_block, "mdh", "length", "length")
    angle = reader.unit_factor(mdh_block, "mdh", "angle", "angle")
    mdh = []
    for i, row in enumerate(reader.rows(reader.get(mdh_block, "joints", "mdh"), N_JOINTS, "mdh.joints")):
        where = f"mdh.joints[{i}]"
        j = reader.joint_index(row, "j", i + 1, where)
        antecedent = reader.integer(reader.get(row, "antecedent", where), f"{where}.antecedent")
        if not 0 <= antecedent < j:
            raise reader.fail(f"{where}.antecedent", f"must be a joint before {j} or 0, got {antecedent}")
        values = {
            key: reader.number(reader.get(row, key, where), f"{where}.{key}")
            for key in ("gamma", "b", "alpha", "d", "r")
        }
        mdh.append(
            MdhJoint(
                j=j,
                antecedent=antecedent,
                gamma=values["gamma"] * angle,
                alpha=values["alpha"] * angle,
                b=values["b"] * length,
                d=values["d"] * length,
                r=values["r"] * length,
            )
        )

    # Table 4
    motor_block = reader.get(data, "motors", "")
    speed = reader.unit_factor(motor_block, "motors", "no_load_speed", "angular_speed")
    stall = reader.unit_factor(motor_block, "motors", "stall_torque", "torque")
    nominal = reader.unit_factor(motor_block, "motors", "nominal_torque", "torque")
    mirrored = reader.get(motor_block, "left_arm_mirrors_right", "motors")
    if mirrored is not True:
        raise reader.fail("motors.left_arm_mirrors_right", "only true is supported (Table 4 gives one arm)")
    rotor = reader.unit_factor(motor_block, "motors", "rotor_inertia", "inertia")
    motors = []
    for i, row in enumerate(reader.rows(reader.get(motor_block, "joints", "motors"), ARM_JOINTS, "motors.joints")):
        where = f"motors.joints[{i}]"
        j = reader.joint_index(row, "j", i + 1, where)
        values = {
            key: reader.number(reader.get(row, key, where), f"{where}.{key}")
            for key in ("no_load_speed", "stall_torque", "nominal_torque", "reduction", "rotor_inertia")
        }
        for key, value in values.items():
            if value < 0.0 or (value == 0.0 and key != "rotor_inertia"):
                raise reader.fail(f"{where}.{key}", f"must be positive, got {value}")
        motors.append(
            Motor(
                j=j,
                no_load_speed=values["no_load_speed"] * speed,
                stall_torque=values["stall_torque"] * stall,
                nominal_torque=values["nominal_torque"] * nominal,
                reduction=values["reduction"],
                rotor_inertia=values["rotor_inertia"] * rotor,
            )
        )
    motors += [
        Motor(
            j=m.j + ARM_JOINTS,
            no_load_speed=m.no_load_speed,
            stall_torque=m.stall_torque,
            nominal_torque=m.nominal_torque,
            reduction=m.reduction,
            rotor_inertia=m.rotor_inertia,
        )
        for m in list(motors)
    ]

    # joint losses (not in the paper)
    loss_block = reader.get(data, "joint_losses", "")
    damping_unit = reader.unit_factor(loss_block, "joint_losses", "damping", "rotational_damping")
    friction_unit = reader.unit_factor(loss_block, "joint_losses", "friction_loss", "torque")
    if reader.get(loss_block, "left_arm_mirrors_right", "joint_losses") is not True:
        raise reader.fail("joint_losses.left_arm_mirrors_right", "only true is supported (one arm is given)")
    losses = []
    for i, row in enumerate(
        reader.rows(reader.get(loss_block, "joints", "joint_losses"), ARM_JOINTS, "joint_losses.joints")
    ):
        where = f"joint_losses.joints[{i}]"
        j = reader.joint_index(row, "j", i + 1, where)
        values = {
            key: reader.number(reader.get(row, key, where), f"{where}.{key}") for key in ("damping", "friction_loss")
        }
        for key, value in values.items():
            if value < 0.0:
                raise reader.fail(f"{where}.{key}", f"must be zero or positive, got {value}")
        losses.append(
            JointLosses(
                j=j, damping=values["damping"] * damping_unit, friction_loss=values["friction_loss"] * friction_unit
            )
        )
    losses += [
        JointLosses(j=loss.j + ARM_JOINTS, damping=loss.damping, friction_loss=loss.friction_loss)
        for loss in list(losses)
    ]

    # NAO's description
    nao = reader.get(data, "nao_description", "")
    nao_source = str(reader.get(nao, "source", "nao_description"))
    nao_length = reader.unit_factor(nao, "nao_description", "length", "length")
    nao_angle = reader.unit_factor(nao, "nao_description", "angle", "angle")
    nao_mass = reader.unit_factor(nao, "nao_description", "mass", "mass")
    nao_inertia = reader.unit_factor(nao, "nao_description", "inertia", "inertia")
    joints = []
    names_seen: set[str] = set()
    for i, row in enumerate(
        reader.rows(reader.get(nao, "joints", "nao_description"), N_JOINTS, "nao_description.joints")
    ):
        where = f"nao_description.joints[{i}]"
        j = reader.joint_index(row, "j", i + 1, where)
        name = reader.get(row, "name", where)
        if not isinstance(name, str) or not name or name in names_seen:
            raise reader.fail(f"{where}.name", f"expected a unique non-empty name, got {name!r}")
        names_seen.add(name)
        axis = reader.vector(reader.get(row, "axis", where), 3, f"{where}.axis")
        if not math.isclose(float(np.linalg.norm(axis)), 1.0, rel_tol=1e-9):
            raise reader.fail(f"{where}.axis", f"must be a unit vector, got {axis.tolist()}")
        lower = reader.number(reader.get(row, "lower", where), f"{where}.lower") * nao_angle
        upper = reader.number(reader.get(row, "upper", where), f"{where}.upper") * nao_angle
        if not lower < upper:
            raise reader.fail(f"{where}.upper", f"must exceed lower ({lower} >= {upper})")
        velocity = reader.number(reader.get(row, "velocity", where), f"{where}.velocity")
        if velocity <= 0.0:
            raise reader.fail(f"{where}.velocity", f"must be positive, got {velocity}")
        sign = reader.integer(reader.get(row, "nao_sign", where), f"{where}.nao_sign")
        if sign not in (-1, 1):
            raise reader.fail(f"{where}.nao_sign", f"must be 1 or -1, got {sign}")
        joints.append(
            NaoJoint(
                j=j,
                name=name,
                axis=axis,
                lower=lower,
                upper=upper,
                velocity=velocity * nao_angle,
                nao_sign=sign,
                origin=reader.vector(reader.get(row, "origin", where), 3, f"{where}.origin") * nao_length,
                nao_offset=reader.number(reader.get(row, "nao_offset", where), f"{where}.nao_offset") * nao_angle,
            )
        )

    links = []
    for i, row in enumerate(
        reader.rows(reader.get(nao, "links", "nao_description"), N_JOINTS, "nao_description.links")
    ):
        where = f"nao_description.links[{i}]"
        j = reader.joint_index(row, "j", i + 1, where)
        mass = reader.number(reader.get(row, "mass", where), f"{where}.mass") * nao_mass
        if mass <= 0.0:
            raise reader.fail(f"{where}.mass", f"must be positive, got {mass}")
        inertia = _symmetric(reader.vector(reader.get(row, "inertia", where), 6, f"{where}.inertia")) * nao_inertia
        _check_positive_definite(reader, inertia, f"{where}.inertia")
        links.append(
            LinkInertial(
                j=j,
                name=str(reader.get(row, "name", where)),
                mass=mass,
                inertia_com=inertia,
                com=reader.vector(reader.get(row, "com", where), 3, f"{where}.com") * nao_length,
            )
        )

    # Table 5, literal
    table5_block = reader.get(data, "paper_table5", "")
    t5_mass = reader.unit_factor(table5_block, "paper_table5", "mass", "mass")
    t5_moment = reader.unit_factor(table5_block, "paper_table5", "first_moment", "first_moment")
    t5_inertia = reader.unit_factor(table5_block, "paper_table5", "inertia", "inertia")
    table5 = []
    for i, row in enumerate(
        reader.rows(reader.get(table5_block, "columns", "paper_table5"), ARM_JOINTS, "paper_table5.columns")
    ):
        where = f"paper_table5.columns[{i}]"
        link = reader.joint_index(row, "link", i + 1, where)
        mass = reader.number(reader.get(row, "mass", where), f"{where}.mass") * t5_mass
        if mass <= 0.0:
            raise reader.fail(f"{where}.mass", f"must be positive, got {mass}")
        inertia = _symmetric(reader.vector(reader.get(row, "inertia", where), 6, f"{where}.inertia")) * t5_inertia
        _check_positive_definite(reader, inertia, f"{where}.inertia")
        table5.append(
            Table5Column(
                link=link,
                mass=mass,
                inertia_origin=inertia,
                first_moment=reader.vector(reader.get(row, "first_moment", where), 3, f"{where}.first_moment")
                * t5_moment,
            )
        )

    return RobotConfig(
        source=source,
        gravity=gravity,
        mdh=tuple(mdh),
        motors=tuple(motors),
        nao_joints=tuple(joints),
        nao_links=tuple(links),
        table5=tuple(table5),
        inertia_source=str(chosen),
        nao_description_source=nao_source,
        joint_losses=tuple(losses),
    )
