"""A recorded run's time series (:class:`nao_coop_dynamics.report.run_series.RunSeries`) from its
decoded messages (:func:`.reader.read_messages`); times are the messages' stamps (simulated
time in a lock-step run), from the first joint_states.
"""

from __future__ import annotations

import numpy as np

from nao_coop_dynamics.bags.analysis import seconds, topic_key
from nao_coop_dynamics.report.run_series import RunSeries, SchemeSegment
from nao_coop_kinematics.runtime.joint_states import order_by_name


def run_series(messages: list[tuple[str, int, object]], names: list[str]) -> RunSeries:
    """The series of a run from its decoded messages.

    Args:
        messages: (topic, log time ns, message), as ``reader.read_messages`` yields them.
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
    tau = np.array(
        [
            order_by_name(list(unique[s].name), list(unique[s].effort), names, "effort", allow_empty=True)
            if len(unique[s].effort)
            else np.full(len(names), np.nan)
            for s in stamps
        ]
    )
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
        series.segments.append(
            SchemeSegment(
                start=start, end=stop, mask=m.mask, paper_number=int(m.paper_number), sequence=int(m.sequence)
            )
        )
    return series
