"""The robot a node runs, as its messages and parameters see it: the joint names on
joint_states and commands, the conversion between the model's angles and the messages', the
actuated sets a mask names, Table 2's number of one, and the quantities a schema's sizes name.

Two kinds, one interface (:class:`SuiteRobot`):

- :class:`NaoRobot`: the paper's NAO T14 (config/nao_t14.yaml, the MDH model and Table 2),
  what the suite ran before it knew URDFs; the messages carry NAO's own angles;
- :class:`DescribedRobot`: any pair of arms from its URDF and description (config/robots/),
  loaded by the node's ``robot`` parameter; the messages carry the URDF's joints, in the
  description's order (the first arm, then the second), angles as the URDF has them. Its masks
  have N_first + N_second digits, it has no Table 2 (``paper_number`` 0), and it is known by its
  fingerprint (model/robot_fingerprint.py), not by its name.

Pure: the description is read once, at the node's start.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from nao_coop_kinematics.model.arm_pair import ArmPair, build_arm_pair
from nao_coop_kinematics.model.robot_config import ConfigError, RobotConfig
from nao_coop_kinematics.model.robot_description import load_description
from nao_coop_kinematics.model.robot_fingerprint import robot_fingerprint
from nao_coop_kinematics.schemes import SchemeError, SchemeTable, joint_mask, parse_joint_set_text

NAO = ""  # the ``robot`` parameter's value for the paper's NAO model


@dataclass(frozen=True, order=True)
class DescribedJointSet:
    """A set of a described robot's motors: ``joints`` (0-based, description order, increasing)
    of ``n`` joints, the first arm's ``n_first``."""

    joints: tuple[int, ...]
    n: int
    n_first: int

    @functools.cached_property
    def actuated(self) -> list[int]:
        return list(self.joints)

    @functools.cached_property
    def dependent(self) -> list[int]:
        return [j for j in range(self.n) if j not in self.joints]

    @property
    def mask(self) -> str:
        return joint_mask(self.joints, self.n, self.n_first)

    @property
    def joint_numbers(self) -> list[int]:
        return [j + 1 for j in self.joints]

    @property
    def cooperative(self) -> bool:
        """Both arms carry at least one motor."""
        return any(j < self.n_first for j in self.joints) and any(j >= self.n_first for j in self.joints)

    def __str__(self) -> str:
        return self.mask


class SuiteRobot(Protocol):
    """What a node needs of its robot (the module docstring)."""

    name: str
    joint_names: tuple[str, ...]
    n_first: int
    m: int

    def parse(self, text: str):
        """The actuated set a mask (or joint names, or for NAO a Table 2 number) names;
        SchemeError (one line) otherwise."""

    def paper_number(self, joint_set) -> int:
        """Table 2's number of the set; 0 where there is none."""

    def to_message(self, q: np.ndarray) -> np.ndarray:
        """The model's angles as the messages carry them."""

    def rate_to_message(self, qd: np.ndarray) -> np.ndarray:
        """Rates (and torques) as the messages carry them."""

    def rate_from_message(self, qd: np.ndarray) -> np.ndarray:
        """Rates (and torques) from a message, in the model's signs."""


class NaoRobot:
    """The paper's NAO (config/nao_t14.yaml and Table 2)."""

    name = "nao_t14"
    m = 4

    def __init__(self, config: RobotConfig, table: SchemeTable):
        from nao_coop_kinematics.actuation import parse_joint_set, table_number

        self.config, self.table = config, table
        self.joint_names = tuple(config.joint_names)
        self.n_first = len(self.joint_names) // 2
        self._parse, self._number = parse_joint_set, table_number

    def parse(self, text: str):
        """A mask or a Table 2 number, as ``actuation_scheme`` announcements have always been read
        (joint names are set_scheme's and initial_scheme's, through their own parse)."""
        return self._parse(self.table, text)

    def paper_number(self, joint_set) -> int:
        return self._number(self.table, joint_set)

    def to_message(self, q: np.ndarray) -> np.ndarray:
        return self.config.to_nao(q)

    def rate_to_message(self, qd: np.ndarray) -> np.ndarray:
        return self.config.rate_to_nao(qd)

    def rate_from_message(self, qd: np.ndarray) -> np.ndarray:
        return self.config.rate_from_nao(qd)


class DescribedRobot:
    """A pair of arms from its description (the module docstring).

    Args:
        pair: the arms, their loop closed at the initial configuration (closure.pair_closure.closed_initial).
        m: the closed chain's mobility (analysis.pair_census.mobility).
    """

    def __init__(self, pair: ArmPair, m: int):
        self.pair, self.m = pair, int(m)
        self.name = pair.name
        self.joint_names = tuple(pair.joint_names)
        self.n_first = pair.n_first
        self.fingerprint = robot_fingerprint(pair)

    @property
    def n(self) -> int:
        return len(self.joint_names)

    def joint_set(self, joints: Sequence[int]) -> DescribedJointSet:
        return DescribedJointSet(tuple(sorted(int(j) for j in joints)), self.n, self.n_first)

    def parse(self, text: str) -> DescribedJointSet:
        """A mask of N_first + N_second digits or joint names naming m to N motors."""
        s = text.strip()
        if re.fullmatch(r"[0-9]+", s) and not set(s) <= {"0", "1"}:  # a number (0/1 digits: a mask)
            n2 = self.n - self.n_first
            raise SchemeError(
                f"scheme {text.strip()!r}: Table 2's numbers are NAO's; {self.name} takes a mask of "
                f"{self.n_first}+{n2} digits or joint names"
            )
        joints = parse_joint_set_text(text, self.joint_names, self.n_first)
        if len(joints) < self.m:
            raise SchemeError(f"{text.strip()!r} actuates {len(joints)} joints: {self.name} needs {self.m} at least")
        return self.joint_set(joints)

    def paper_number(self, joint_set) -> int:
        return 0

    def to_message(self, q: np.ndarray) -> np.ndarray:
        return np.asarray(q, dtype=float)

    rate_to_message = rate_from_message = to_message
    # RobotConfig's names for the same, which the message adapters (ros/joint_state_msgs.py,
    # ros/joint_state_intake.py) call on the robot they are given
    to_nao = from_nao = rate_to_nao = rate_from_nao = to_message


def load_described_robot(name_or_file: str) -> DescribedRobot:
    """The described robot of a node's ``robot`` parameter: a shipped description's name
    (config/robots/NAME.yaml) or a description file.

    Raises:
        ConfigError: the description cannot be read, or its loop not closed (one line).
    """
    from nao_coop_kinematics.analysis.pair_census import MobilityError, mobility
    from nao_coop_kinematics.closure.pair_closure import closed_initial

    pair = closed_initial(build_arm_pair(load_description(name_or_file)))
    try:
        return DescribedRobot(pair, mobility(pair).m)
    except MobilityError as error:
        raise ConfigError(f"robot {name_or_file}: {error}") from None


def load_suite_robot(value: str):
    """The robot of a node's ``robot`` parameter: :data:`NAO` (empty) or ``nao_t14`` (what a
    launch file passes by default) for the paper's NAO, else a described robot
    (:func:`load_described_robot`).

    Raises:
        ConfigError: one line naming what is wrong.
    """
    if value.strip() in (NAO, NaoRobot.name):
        from nao_coop_kinematics.model.config_io import load_robot_config, load_table2

        return NaoRobot(load_robot_config(), SchemeTable(load_table2()))
    return load_described_robot(value.strip())


def default_scheme(robot: DescribedRobot) -> str:
    """A described robot's ``initial_scheme`` by default: the first of :func:`holding_schemes`."""
    return robot.joint_set(holding_schemes(robot)[0][0]).mask


def holding_schemes(robot: DescribedRobot) -> list[tuple[tuple[int, ...], float]]:
    """The census' admissible schemes that are regular at the initial configuration, by how
    easily they hold the arms at rest there: (scheme, largest |tau_j| / peak_j), smallest first
    (arm_pair.peak_torques). Holding at rest, the CLIDM is N_A^T tau_A = N^T g (g: gravity's
    torques), one m x m solve per scheme, batched.

    Raises:
        ConfigError: no admissible scheme, or none regular there (one line).
    """
    import pinocchio as pin

    from nao_coop_kinematics.analysis.pair_census import ADMISSIBLE_SIGMA, pair_census
    from nao_coop_kinematics.closure.pair_constraint import motion_basis
    from nao_coop_kinematics.model.arm_pair import peak_torques

    pair = robot.pair
    census = pair_census(pair)
    if not census.admissible:
        raise ConfigError(f"robot {robot.name}: no admissible scheme (nao-coop --robot {robot.name} schemes)")
    schemes = np.array([v.actuated for v in census.admissible])
    data = pair.model.createData()
    basis = motion_basis(pair, data, pair.q_initial, robot.m)
    if basis is None:
        raise ConfigError(f"robot {robot.name}: its initial configuration is a special one (J_c loses rank)")
    gravity = pin.computeGeneralizedGravity(pair.model, data, pair.to_pinocchio(pair.q_initial))[pair.v_index]
    rows = basis[schemes]  # (S, m, m): N_A of each scheme
    regular = np.linalg.svd(rows, compute_uv=False)[:, -1] > ADMISSIBLE_SIGMA  # not singular here
    if not regular.any():
        raise ConfigError(f"robot {robot.name}: every admissible scheme is singular at its initial configuration")
    schemes, rows = schemes[regular], rows[regular]
    rhs = np.broadcast_to(basis.T @ gravity, (len(schemes), robot.m))[..., None]
    tau = np.linalg.solve(np.transpose(rows, (0, 2, 1)), rhs)[..., 0]
    ratio = np.abs(tau / peak_torques(pair)[schemes]).max(axis=1)
    order = np.argsort(ratio, kind="stable")
    return [(tuple(int(j) for j in schemes[k]), float(ratio[k])) for k in order]
