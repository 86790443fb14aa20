"""Actuation schemes: which 4 of the 10 joints are actuated.

Notation of the paper: a mask "10100-10001" (joints 1-5, a dash, joints 6-10; 1 =
actuated). Internally a scheme is the sorted tuple of its 0-based actuated joint indices.
The left/right mirror maps joint i to i+5 (and back); Table 2 numbers each mirror pair
once. Pure: Table 2 is passed in as rows (see ``config_io.load_table2``).
"""

from __future__ import annotations

import functools
import itertools
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from nao_coop_kinematics.model.robot_config import ARM_JOINTS, N_JOINTS

N_ACTUATED = 4  # a minimal scheme: the closed chain has 4 degrees of freedom
ARM = ARM_JOINTS

_MASK = re.compile(r"^[01]{5}-[01]{5}$")


class SchemeError(ValueError):
    """A scheme that cannot be parsed: the message says what was wrong."""


class JointSet:
    """What any set of actuated joints is, whatever its size: identified by the sorted tuple
    ``joints`` of its 0-based joints (a field of the frozen dataclasses that use this)."""

    joints: tuple[int, ...]

    @functools.cached_property
    def actuated(self) -> list[int]:
        """The actuated joints (0-based), as a list: it indexes arrays (a tuple would index dimensions)."""
        return list(self.joints)

    @property
    def mask(self) -> str:
        bits = "".join("1" if j in self.joints else "0" for j in range(N_JOINTS))
        return f"{bits[:ARM]}-{bits[ARM:]}"

    @property
    def joint_numbers(self) -> list[int]:
        """1-based joint numbers, as the paper writes q_a = [q_i q_j q_k q_l]."""
        return [j + 1 for j in self.joints]

    def mirror(self):
        """The same set with the arms exchanged (joint i <-> i + 5)."""
        return type(self)(tuple(sorted((j + ARM) % N_JOINTS for j in self.joints)))

    @property
    def self_symmetric(self) -> bool:
        return self.mirror() == self

    @property
    def cooperative(self) -> bool:
        """Both arms carry at least one actuator."""
        return any(j < ARM for j in self.joints) and any(j >= ARM for j in self.joints)

    def __str__(self) -> str:
        return self.mask


@dataclass(frozen=True, order=True)
class Scheme(JointSet):
    """A scheme: its identity is the sorted tuple ``joints`` of its 4 actuated joints (0-based)."""

    joints: tuple[int, ...]

    def __post_init__(self) -> None:
        if (
            len(self.joints) != N_ACTUATED
            or len(set(self.joints)) != N_ACTUATED
            or any(not 0 <= j < N_JOINTS for j in self.joints)
            or tuple(sorted(self.joints)) != self.joints
        ):
            raise SchemeError(f"a scheme actuates 4 distinct joints of 0-9 in order, got {self.joints}")

    @functools.cached_property
    def dependent(self) -> list[int]:
        """The 6 non-actuated joints (0-based; the paper's passive and cut joints together)."""
        return [j for j in range(N_JOINTS) if j not in self.joints]


def all_schemes() -> list[Scheme]:
    """The 210 schemes, in lexicographic order of their joint indices."""
    return [Scheme(c) for c in itertools.combinations(range(N_JOINTS), N_ACTUATED)]


def parse_mask(text: str) -> Scheme:
    text = text.strip()
    if not _MASK.match(text):
        raise SchemeError(f"mask {text!r} is not 5+5 bits separated by a dash (like 10100-10001)")
    bits = text.replace("-", "")
    actuated = tuple(j for j, bit in enumerate(bits) if bit == "1")
    if len(actuated) != N_ACTUATED:
        raise SchemeError(f"mask {text!r} actuates {len(actuated)} joints, not 4")
    return Scheme(actuated)


class SchemeTable:
    """Table 2 of the paper: its numbers for the 110 mirror classes of the 210 schemes."""

    def __init__(self, rows: Iterable[tuple[int, str, bool]]):
        self.printed: dict[int, Scheme] = {}
        self.number_of: dict[Scheme, int] = {}
        for number, mask, self_symmetric in rows:
            scheme = parse_mask(mask)
            if scheme.self_symmetric != self_symmetric:
                raise SchemeError(f"Table 2 row {number}: {mask} self_symmetric={self_symmetric} is wrong")
            for member in {scheme, scheme.mirror()}:
                if member in self.number_of:
                    raise SchemeError(f"Table 2 row {number}: {member} already numbered {self.number_of[member]}")
                self.number_of[member] = number
            self.printed[number] = scheme
        if len(self.number_of) != 210 or len(self.printed) != 110:
            raise SchemeError(
                f"Table 2 must cover the 210 schemes in 110 rows, got {len(self.number_of)} in {len(self.printed)}"
            )

    def number(self, scheme: Scheme) -> int:
        return self.number_of[scheme]

    def distinct(self) -> list[Scheme]:
        """The 110 schemes as printed in Table 2, in its order."""
        return [self.printed[n] for n in sorted(self.printed)]

    def parse(self, text: str, joint_names: Sequence[str] | None = None) -> Scheme:
        """A mask, a Table 2 number (the mask printed there) or comma-separated joint names."""
        text = text.strip()
        if not text:
            raise SchemeError("empty scheme")
        if re.fullmatch(r"[+-]?[0-9]+", text):  # ASCII digits only ("²".isdigit() is True)
            number = int(text)
            if number not in self.printed:
                raise SchemeError(f"scheme number {number} is not in Table 2 (1-110)")
            return self.printed[number]
        if "," in text or (joint_names is not None and text in joint_names):
            if joint_names is None:
                raise SchemeError("joint names given but no joint names known")
            names = [name.strip() for name in text.split(",")]
            unknown = [name for name in names if name not in joint_names]
            if unknown:
                raise SchemeError(f"unknown joint names {unknown} (known: {', '.join(joint_names)})")
            if len(set(names)) != len(names):
                raise SchemeError(f"duplicated joint names in {text!r}")
            if len(names) != N_ACTUATED:
                raise SchemeError(f"{len(names)} joint names given, a scheme actuates 4")
            return Scheme(tuple(sorted(list(joint_names).index(name) for name in names)))
        return parse_mask(text)


# ----------------------------------------------------------------- any described pair
def joint_mask(actuated: Iterable[int], n: int, n_first: int) -> str:
    """A joint set of a described pair as a mask: the first arm's digits, a dash, the second's."""
    chosen = set(actuated)
    bits = "".join("1" if j in chosen else "0" for j in range(n))
    return f"{bits[:n_first]}-{bits[n_first:]}"


def parse_joint_set_text(text: str, joint_names: Sequence[str], n_first: int) -> tuple[int, ...]:
    """A described pair's joint set from a mask of N_first + N_second digits (the dash between
    the arms optional) or a list of joint names (commas or spaces).

    Returns:
        The actuated joints, sorted, 0-based in the description's order.

    Raises:
        SchemeError: one line saying what is wrong.
    """
    text = text.strip()
    n = len(joint_names)
    if re.fullmatch(r"[01-]+", text):
        parts = text.split("-")
        if len(parts) > 2 or (len(parts) == 2 and (len(parts[0]), len(parts[1])) != (n_first, n - n_first)):
            raise SchemeError(f"mask {text!r} is not {n_first}+{n - n_first} digits with a dash between the arms")
        bits = "".join(parts)
        if len(bits) != n:
            raise SchemeError(f"mask {text!r} has {len(bits)} digits for {n} joints")
        actuated = tuple(j for j, bit in enumerate(bits) if bit == "1")
    else:
        names = [name for name in re.split(r"[,\s]+", text) if name]
        if unknown := [name for name in names if name not in joint_names]:
            raise SchemeError(f"no joint {unknown[0]!r} (the joints: {', '.join(joint_names)})")
        if len(set(names)) != len(names):
            raise SchemeError(f"joint set {text!r} names a joint twice")
        actuated = tuple(sorted(joint_names.index(name) for name in names))
    if not actuated:
        raise SchemeError(f"joint set {text!r} actuates no joint")
    return actuated
