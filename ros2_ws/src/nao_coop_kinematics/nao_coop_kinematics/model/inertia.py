"""Link inertias in the MDH frames, from either source, as Pinocchio inertias.

- ``nao_urdf``: NAO's description gives mass, centre of mass and inertia about the
  centre of mass in NAO's link axes; X_j (MDH frame j -> NAO link frame j) moves them
  into MDH frame j.
- ``paper_literal``: Table 5 as printed, in the Khalil convention (first moments and
  inertia about the frame origin, in MDH frame j), identical for both arms, the
  "extended link 5" column on link 5 and nothing on link 10.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from nao_coop_kinematics.model.robot_config import ARM_JOINTS, N_JOINTS, LinkInertial, RobotConfig, Table5Column


def nao_link_to_mdh(link: LinkInertial, x_j: np.ndarray) -> pin.Inertia:
    """A link's URDF inertial data moved from NAO link axes into MDH frame j."""
    rotation, translation = x_j[:3, :3], x_j[:3, 3]
    com_mdh = rotation @ link.com + translation
    inertia_mdh = rotation @ link.inertia_com @ rotation.T
    return pin.Inertia(link.mass, com_mdh, inertia_mdh)


def mdh_to_nao_link(inertia: pin.Inertia, x_j: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Inverse of :func:`nao_link_to_mdh`: (mass, com, inertia about com) in NAO link axes."""
    rotation, translation = x_j[:3, :3], x_j[:3, 3]
    com = rotation.T @ (np.asarray(inertia.lever) - translation)
    return float(inertia.mass), com, rotation.T @ np.asarray(inertia.inertia) @ rotation


def khalil_parameters(column: Table5Column) -> np.ndarray:
    """Pinocchio's dynamic-parameter vector [m, mx, my, mz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz].

    Khalil's XX..ZZ about the frame origin and first moments are exactly what Pinocchio's
    ``Inertia.FromDynamicParameters`` takes; only the order differs.
    """
    i = column.inertia_origin
    return np.array([column.mass, *column.first_moment, i[0, 0], i[0, 1], i[1, 1], i[0, 2], i[1, 2], i[2, 2]])


def table5_to_pinocchio(column: Table5Column) -> pin.Inertia:
    return pin.Inertia.FromDynamicParameters(khalil_parameters(column))


def pinocchio_to_table5(inertia: pin.Inertia, link: int) -> Table5Column:
    """Inverse of :func:`table5_to_pinocchio` (SI)."""
    m, mx, my, mz, ixx, ixy, iyy, ixz, iyz, izz = inertia.toDynamicParameters()
    origin = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    return Table5Column(link=link, mass=float(m), first_moment=np.array([mx, my, mz]), inertia_origin=origin)


def link_inertias(config: RobotConfig, x_links: list[np.ndarray]) -> list[pin.Inertia]:
    """The 10 link inertias in their MDH frames, from ``config.inertia_source``.

    ``x_links`` are the constant transforms X_j of :func:`nao_description.mdh_to_nao_links`.
    """
    if config.inertia_source == "nao_urdf":
        return [nao_link_to_mdh(link, x_j) for link, x_j in zip(config.nao_links, x_links)]
    if config.inertia_source == "paper_literal":
        right = [table5_to_pinocchio(column) for column in config.table5]
        left = [table5_to_pinocchio(column) for column in config.table5[: ARM_JOINTS - 1]]
        inertias = right + left + [pin.Inertia.Zero()]
        assert len(inertias) == N_JOINTS
        return inertias
    raise ValueError(f"unknown inertia source {config.inertia_source!r}")
