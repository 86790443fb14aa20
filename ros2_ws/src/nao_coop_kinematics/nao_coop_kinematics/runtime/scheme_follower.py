"""The actuation scheme a node works under, adopted at the node's next cycle. Pure."""

from __future__ import annotations

from collections.abc import Callable

from nao_coop_kinematics.actuation import ActuatedSet, parse_joint_set
from nao_coop_kinematics.schemes import Scheme, SchemeTable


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

    Args:
        table: Table 2.
        initial: the scheme at start.
        minimal: picks a redundant set's 4-joint stand-in (default: its first one).
    """

    def __init__(
        self,
        table: SchemeTable,
        initial: Scheme | ActuatedSet,
        minimal: Callable[[ActuatedSet], Scheme] = first_minimal,
    ):
        self.table = table
        self.minimal = minimal
        self.joint_set: Scheme | ActuatedSet = initial
        self.scheme = self._stand_in(initial)
        self.sequence = 0
        self.pending: tuple[int, Scheme | ActuatedSet] | None = None

    def _stand_in(self, joint_set: Scheme | ActuatedSet) -> Scheme:
        return joint_set if isinstance(joint_set, Scheme) else self.minimal(joint_set)

    def choose_with(self, minimal: Callable[[ActuatedSet], Scheme]) -> None:
        """Pick redundant sets' stand-ins with ``minimal`` from now on (the one in force too)."""
        self.minimal = minimal
        self.scheme = self._stand_in(self.joint_set)

    @property
    def redundant(self) -> bool:
        """More than 4 joints are actuated."""
        return not isinstance(self.joint_set, Scheme)

    def offer(self, mask: str, sequence: int) -> None:
        """An announced scheme (4 to 10 joints); raises SchemeError for a mask that cannot be parsed."""
        joint_set = parse_joint_set(self.table, mask)
        if sequence != self.sequence:
            self.pending = (sequence, joint_set)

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
