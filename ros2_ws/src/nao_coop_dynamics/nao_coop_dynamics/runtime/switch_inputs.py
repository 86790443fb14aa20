"""What the scheme manager screens a switch against: the last measured state, the streamed
reference not yet passed, then the kinematics node's whole plan beyond it. Pure: the times
are the messages' stamps.

The service thread reads while the streams' thread writes: every change replaces a list
whole, so that a reader never sees one emptied halfway through a batch.
"""

from __future__ import annotations

import numpy as np

Sample = tuple[np.ndarray, np.ndarray, np.ndarray]  # (q, qd, qdd), MDH


class SwitchInputs:
    """The reference ahead of the measured time, and the measured state."""

    def __init__(self) -> None:
        self.now = 0.0  # the last measured time [s]
        self.q_measured: np.ndarray | None = None
        self.reference: list[tuple[float, Sample]] = []  # streamed, by time, from the measured time on
        self.plan: list[tuple[float, Sample]] = []  # the kinematics node's whole plan ahead

    def measured(self, t: float, q: np.ndarray) -> None:
        """A measured state at ``t``: the reference samples it has passed are dropped."""
        self.now, self.q_measured = t, q
        self.reference = [(tt, s) for tt, s in self.reference if tt >= t - 1e-9]

    def streamed(self, t: float, sample: Sample) -> None:
        """A reference sample for ``t``; one at or before the last replaces what it overlaps (a re-plan)."""
        self.reference = [(tt, s) for tt, s in self.reference if tt < t] + [(t, sample)]

    def planned(self, plan: list[tuple[float, Sample]]) -> None:
        """The kinematics node's plan ahead, replacing the previous one."""
        self.plan = plan

    def ahead(self) -> list[Sample]:
        """The reference a switch would follow: the streamed samples, then the plan past the last of them."""
        reference = self.reference
        last = reference[-1][0] if reference else self.now
        return [sample for _, sample in reference] + [sample for t, sample in self.plan if t > last + 1e-9]

    def at_rest(self, limit: float) -> bool:
        """Every streamed sample's joint rates within ``limit`` [rad/s] (true when none is buffered)."""
        return all(np.abs(qd).max() <= limit for _, (_, qd, _) in self.reference)

    @property
    def known(self) -> bool:
        """Enough for the automatic mode: a measured state and two reference samples at least."""
        return len(self.reference) >= 2 and self.q_measured is not None
