"""The actuation scheme a node works under, adopted at the node's next cycle. Pure.

Once a fault switch is announced (scheme_sequences.py), an announcement of a lower sequence is
ignored: it was made before the fault, for a scheme that may actuate the lost joint.
"""

from __future__ import annotations

from collections.abc import Callable
from enum import StrEnum

from nao_coop_kinematics.actuation import ActuatedSet, parse_joint_set
from nao_coop_kinematics.runtime.log_line import LogLine, Severity
from nao_coop_kinematics.runtime.scheme_sequences import is_fault_sequence
from nao_coop_kinematics.schemes import Scheme, SchemeTable


class Offer(StrEnum):
    """What :meth:`SchemeFollower.offer` did with an announcement."""

    CURRENT = "current"  # the sequence in force: nothing to do
    PENDING = "pending"  # adopted at the next cycle
    SUPERSEDED = "superseded"  # below the last fault switch: ignored


def superseded_line(mask: str, sequence: int, floor: int) -> LogLine:
    """The line of an announcement ignored below the fault switch ``floor`` (counted on /diagnostics)."""
    text = f"actuation_scheme {mask} (sequence {sequence}) ignored: older than the fault switch {floor}"
    return LogLine(text, "actuation_scheme/superseded", Severity.WARN)


def first_minimal(actuated: ActuatedSet) -> Scheme:
    """The default 4-joint stand-in of a redundant set: its first 4-joint scheme."""
    return actuated.minimal_schemes()[0]


class SchemeFollower:
    """The actuated joints in force and the ones announced for the next cycle.

    The kinematics node and the controller announce nothing themselves: they follow the
    scheme manager's ``actuation_scheme`` (a mask and a sequence number). A new one is
    pending until :meth:`adopt`, called at the start of a cycle, so that a cycle never mixes
    two schemes.

    ``joint_set`` is what the mask says: a 4-joint Scheme, or an ActuatedSet of 5 to 10 joints
    (redundant actuation). ``scheme`` is always a 4-joint Scheme: ``joint_set`` itself, or for a
    redundant set the 4-joint scheme ``minimal`` picks among those it contains (the one a
    node solves the closure and plans with), chosen when the set is adopted.

    A described robot (runtime/suite_robot.DescribedRobot) passes its ``parse`` and mobility
    ``m``: its sets are DescribedJointSets, a redundant one (more than m joints) its own stand-in
    unless ``minimal`` picks another.

    Args:
        table: Table 2 (None with ``parse``).
        initial: the scheme at start.
        minimal: picks a redundant set's 4-joint stand-in (default: its first one).
        parse: a mask to a joint set (default: Table 2's, NAO's masks).
        m: the closed chain's mobility: a set of more joints is redundant.
    """

    def __init__(
        self,
        table: SchemeTable | None,
        initial: Scheme | ActuatedSet,
        minimal: Callable[[ActuatedSet], Scheme] = first_minimal,
        parse: Callable[[str], object] | None = None,
        m: int | None = None,
    ):
        self.table, self.m = table, m
        self.parse = parse if parse is not None else lambda mask: parse_joint_set(table, mask)
        described = parse is not None and minimal is first_minimal  # a described set stands for itself
        self.minimal = (lambda joint_set: joint_set) if described else minimal
        self.joint_set: Scheme | ActuatedSet = initial
        self.scheme = self._stand_in(initial)
        self.sequence = 0
        self.pending: tuple[int, Scheme | ActuatedSet] | None = None
        self.fault_floor = 0  # the last fault switch's sequence: nothing announced below it is taken

    def _stand_in(self, joint_set: Scheme | ActuatedSet) -> Scheme:
        return self.minimal(joint_set) if self._redundant(joint_set) else joint_set

    def _redundant(self, joint_set) -> bool:
        return len(joint_set.joints) > self.m if self.m is not None else not isinstance(joint_set, Scheme)

    def choose_with(self, minimal: Callable[[ActuatedSet], Scheme]) -> None:
        """Pick redundant sets' stand-ins with ``minimal`` from now on (the one in force too)."""
        self.minimal = minimal
        self.scheme = self._stand_in(self.joint_set)

    @property
    def redundant(self) -> bool:
        """More joints are actuated than the chain has degrees of freedom (NAO: 4)."""
        return self._redundant(self.joint_set)

    def offer(self, mask: str, sequence: int) -> Offer:
        """An announced scheme (4 to 10 joints).

        Args:
            mask: its actuated joints.
            sequence: its sequence on ``actuation_scheme``.

        Returns:
            PENDING (adopted at the next cycle; a fault switch's sequence becomes the floor),
            CURRENT (the sequence in force) or SUPERSEDED (below the floor: ignored, unparsed).

        Raises:
            SchemeError: the mask cannot be parsed (the floor stays).
        """
        if sequence < self.fault_floor:
            return Offer.SUPERSEDED
        joint_set = self.parse(mask)
        if sequence == self.sequence:
            return Offer.CURRENT
        self.pending = (sequence, joint_set)
        if is_fault_sequence(sequence):
            self.fault_floor = sequence
        return Offer.PENDING

    def adopt(self) -> bool:
        """Take the pending scheme, if any; True when the actuated joints changed."""
        if self.pending is None:
            return False
        changed = self.pending[1] != self.joint_set
        self.sequence, self.joint_set = self.pending
        self.pending = None
        if changed:
            self.scheme = self._stand_in(self.joint_set)
        return changed
