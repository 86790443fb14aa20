"""The controller's status changes worth a log line: its input going stale and coming back, a
singular pose, a saturation. Each holds for many cycles; one line at its onset, one at its
clear. Pure: the conditions are passed in."""

from __future__ import annotations

from enum import StrEnum

from nao_coop_kinematics.runtime.edges import Edge, EdgeDetector


class Report(StrEnum):
    """A log line's kind (its counter on /diagnostics)."""

    STALE_INPUT = "stale_input"
    RECOVERED = "recovered"
    SINGULAR = "singular"
    SINGULAR_CLEAR = "singular_clear"
    SATURATION = "saturation"
    SATURATION_CLEAR = "saturation_clear"

    @property
    def warning(self) -> bool:
        """An onset (a warning) rather than a clear."""
        return self in (Report.STALE_INPUT, Report.SINGULAR, Report.SATURATION)


NOTHING: tuple[Report, ...] = ()


class ControllerEdges:
    """Onsets and clears of the stale input, the singular pose and the saturation."""

    def __init__(self) -> None:
        self.stale, self.singular, self.saturation = EdgeDetector(), EdgeDetector(), EdgeDetector()

    @property
    def quiet(self) -> bool:
        """Neither singular nor saturated at the last cycle: a steady cycle has nothing to report."""
        return not (self.singular.active or self.saturation.active)

    def input(self, stale: bool) -> Report | None:
        """The input stale (the watchdog) or fresh (a cycle ran); its report, if it changed."""
        if stale == self.stale.active:
            return None  # the usual case, at every cycle: kept to one comparison
        return Report.STALE_INPUT if self.stale.update(stale) == Edge.ONSET else Report.RECOVERED

    def cycle(self, singular: bool, saturated: bool) -> tuple[Report, ...]:
        """A cycle singular (no torque commanded) and/or saturated (the command clamped): its
        reports, the singular pose's first."""
        edges = self.singular.update(singular), self.saturation.update(saturated)
        if edges == (None, None):
            return NOTHING
        reports = []
        if edges[0] is not None:
            reports.append(Report.SINGULAR if edges[0] == Edge.ONSET else Report.SINGULAR_CLEAR)
        if edges[1] is not None:
            reports.append(Report.SATURATION if edges[1] == Edge.ONSET else Report.SATURATION_CLEAR)
        return tuple(reports)
