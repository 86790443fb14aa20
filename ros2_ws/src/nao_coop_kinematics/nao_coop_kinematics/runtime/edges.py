"""Onsets and clears of a condition (a saturation, a singular pose): what deserves one log
line, where the condition itself holds for many cycles. Pure."""

from __future__ import annotations

from enum import StrEnum


class Edge(StrEnum):
    ONSET = "onset"
    CLEAR = "clear"


class EdgeDetector:
    """Tells when a condition starts and stops holding."""

    def __init__(self) -> None:
        self.active = False

    def update(self, active: bool) -> Edge | None:
        """The condition at this cycle; the edge, if it changed."""
        if active == self.active:
            return None
        self.active = active
        return Edge.ONSET if active else Edge.CLEAR
