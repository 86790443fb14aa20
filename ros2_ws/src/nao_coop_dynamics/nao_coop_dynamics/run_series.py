"""A recorded run as time series, for pictures: measured and reference joint angles, torques,
tracking error, eta, saturation, singularity margin and the scheme segments. Pure: takes
decoded messages (``bag_reader.read_messages``); times are the messages' stamps (simulated
time in a lock-step run), from the first joint_states.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from nao_coop_kinematics.joint_states import order_by_name

from .bag_analysis import seconds, topic_key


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


def run_series(messages: list[tuple[str, int, object]], names: list[str]) -> RunSeries:
    """The series of a run from its decoded messages.

    Args:
        messages: (topic, log time ns, message), as ``bag_reader.read_messages`` yields them.
        names: NAO's joint names, the order of the arrays (``RobotConfig.joint_names``).

    Returns:
        The run's series; times from the first joint_states stamp. Raises ValueError when
        the run has no joint_states.
    """
    by_key: dict[str | None, list] = {}
    for topic, _, msg in messages:
        by_key.setdefault(topic_key(topic), []).append(msg)
    joints = by_key.get("joint_states", [])
    if not joints:
        raise ValueError("the bag has no joint_states")
    # a lock-step driver offers a state again while it waits: keep each stamp once
    unique: dict[float, object] = {}
    for m in joints:
        unique.setdefault(seconds(m.header.stamp), m)
    stamps = sorted(unique)
    t0 = stamps[0]
    q = np.array([order_by_name(list(unique[s].name), list(unique[s].position), names, "position") for s in stamps])
    tau = np.array([order_by_name(list(unique[s].name), list(unique[s].effort), names, "effort", allow_empty=True)
                    if len(unique[s].effort) else np.full(len(names), np.nan) for s in stamps])
    series = RunSeries(names=list(names), t=np.array(stamps) - t0, q=q, tau=tau)
    references: dict[float, np.ndarray] = {}
    for m in by_key.get("reference", []):
        references[seconds(m.stamp)] = order_by_name(list(m.name), list(m.position), names, "reference")
    if references:
        ref_t = sorted(references)
        series.ref_t, series.ref_q = np.array(ref_t) - t0, np.array([references[s] for s in ref_t])
    status = sorted(by_key.get("controller/status", []), key=lambda m: seconds(m.stamp))
    if status:
        series.status_t = np.array([seconds(m.stamp) for m in status]) - t0
        series.tracking_error = np.array([np.nan if m.stale_input else m.tracking_error for m in status])
        series.eta = np.array([m.eta for m in status])
        series.saturated = np.array([m.saturated for m in status])
        series.saturated_joints = [tuple(m.saturated_joints) for m in status]
    kinematics = sorted(by_key.get("kinematics/status", []), key=lambda m: seconds(m.stamp))
    if kinematics:
        series.sigma_t = np.array([seconds(m.stamp) for m in kinematics]) - t0
        series.sigma = np.array([m.min_singular_value for m in kinematics])
    applied = by_key.get("sim_driver/applied_scheme") or by_key.get("actuation_scheme", [])
    applied = sorted({m.sequence: m for m in applied}.values(), key=lambda m: m.sequence)
    end = float(series.t[-1])
    for k, m in enumerate(applied):
        start = max(0.0, seconds(m.stamp) - t0)
        stop = max(0.0, seconds(applied[k + 1].stamp) - t0) if k + 1 < len(applied) else end
        series.segments.append(SchemeSegment(start=start, end=stop, mask=m.mask, paper_number=int(m.paper_number),
                                             sequence=int(m.sequence)))
    return series
