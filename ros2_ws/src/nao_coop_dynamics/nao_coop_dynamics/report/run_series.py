"""A recorded run as time series, for pictures: measured and reference joint angles, torques,
tracking error, eta, saturation, singularity margin and the scheme segments. Plain arrays;
:func:`nao_coop_dynamics.bags.series.run_series` fills them from a bag's decoded messages.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class SchemeSegment:
    """A stretch of time under one scheme, as the driver applied it."""

    start: float
    end: float
    mask: str
    paper_number: int
    sequence: int

    @property
    def label(self) -> str:
        return f"no. {self.paper_number}: {self.mask}" if self.paper_number > 0 else self.mask


@dataclass
class RunSeries:
    """Arrays of one run. Angles in NAO's convention [rad], in ``names`` order."""

    names: list[str]
    t: np.ndarray  # joint_states stamps [s]
    q: np.ndarray  # (n, 10) measured
    tau: np.ndarray  # (n, 10) applied torque [N m] (joint_states effort)
    ref_t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    ref_q: np.ndarray = field(default_factory=lambda: np.zeros((0, 10)))
    status_t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    tracking_error: np.ndarray = field(default_factory=lambda: np.zeros(0))  # [rad]
    eta: np.ndarray = field(default_factory=lambda: np.zeros(0))  # [N^2 m^2 s]
    saturated: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    saturated_joints: list[tuple[str, ...]] = field(default_factory=list)
    sigma_t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    sigma: np.ndarray = field(default_factory=lambda: np.zeros(0))
    segments: list[SchemeSegment] = field(default_factory=list)

    def segment_at(self, time: float) -> SchemeSegment | None:
        """The segment in force at ``time`` (the first one before it starts)."""
        earliest = self.segments[0] if self.segments else None
        return next((s for s in reversed(self.segments) if s.start <= time), earliest)

    def actuated_ever(self) -> list[int]:
        """Joint indices actuated in any segment, in joint order."""
        bits = {j for s in self.segments for j, b in enumerate(s.mask.replace("-", "")) if b == "1"}
        return sorted(bits)
