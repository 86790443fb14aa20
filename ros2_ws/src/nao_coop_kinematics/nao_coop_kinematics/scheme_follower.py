"""The actuation scheme a node works under, adopted at the node's next cycle. Pure."""

from __future__ import annotations

from .schemes import Scheme, SchemeTable


class SchemeFollower:
    """The scheme in force and the one announced for the next cycle.

    The kinematics node and the controller announce nothing themselves: they follow the
    scheme manager's ``actuation_scheme`` (a mask and a sequence number). A new one is
    pending until :meth:`adopt`, called at the start of a cycle, so that a cycle never mixes
    two schemes.
    """

    def __init__(self, table: SchemeTable, initial: Scheme):
        self.table = table
        self.scheme = initial
        self.sequence = 0
        self.pending: tuple[int, Scheme] | None = None

    def offer(self, mask: str, sequence: int) -> None:
        """An announced scheme; raises SchemeError for a mask that cannot be parsed."""
        scheme = self.table.parse(mask)
        if sequence != self.sequence:
            self.pending = (sequence, scheme)

    def adopt(self) -> bool:
        """Take the pending scheme, if any; True when the scheme changed."""
        if self.pending is None:
            return False
        changed = self.pending[1] != self.scheme
        self.sequence, self.scheme = self.pending
        self.pending = None
        return changed
