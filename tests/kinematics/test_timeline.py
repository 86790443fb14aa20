"""Reference paths on one time axis (timeline.py)."""

from __future__ import annotations

import numpy as np

from nao_coop_kinematics.planning.reference import ReferencePath
from nao_coop_kinematics.planning.timeline import Timeline


def ramp(q0: float, q1: float, duration: float, n: int = 11) -> ReferencePath:
    t = np.linspace(0.0, duration, n)
    q = np.outer(q0 + (q1 - q0) * t / duration, np.ones(10))
    qd = np.full((n, 10), (q1 - q0) / duration)
    return ReferencePath(t=t, q=q, qd=qd, qdd=np.zeros((n, 10)), min_sigma=1.0)


def test_before_after_and_between_paths():
    timeline = Timeline(np.zeros(10))
    assert timeline.end_time is None and timeline.at_rest(0.0)
    timeline.append(1.0, ramp(0.0, 1.0, 1.0))
    timeline.append(3.0, ramp(1.0, 2.0, 1.0))
    q, qd, _ = timeline.sample(0.5)
    assert np.all(q == 0) and np.all(qd == 0)  # before the first: at rest at q_rest
    q, qd, _ = timeline.sample(1.5)
    assert np.allclose(q, 0.5) and np.allclose(qd, 1.0)
    q, qd, _ = timeline.sample(2.5)  # between: the first path's end, at rest
    assert np.allclose(q, 1.0) and np.all(qd == 0)
    assert timeline.end_time == 4.0 and np.allclose(timeline.end_configuration(), 2.0)
    assert not timeline.at_rest(3.5) and timeline.at_rest(4.0)


def test_prune_keeps_what_is_still_needed():
    timeline = Timeline(np.zeros(10))
    timeline.append(0.0, ramp(0.0, 1.0, 1.0))
    timeline.append(1.0, ramp(1.0, 2.0, 1.0))
    before = [timeline.sample(t)[0].copy() for t in (1.2, 1.9, 5.0)]
    timeline.prune(1.1)
    assert len(timeline.segments) == 1
    assert all(np.array_equal(a, timeline.sample(t)[0]) for a, t in zip(before, (1.2, 1.9, 5.0)))


def test_remaining_covers_the_ends_of_every_path():
    timeline = Timeline(np.zeros(10))
    timeline.append(0.0, ramp(0.0, 1.0, 1.0))
    timeline.append(1.0, ramp(1.0, 0.0, 1.0))
    times, q, qd, qdd = timeline.remaining(0.33, 0.25)
    assert times[0] == 0.33 and times[-1] == 2.0 and np.all(np.diff(times) > 0)
    assert 1.0 in times.tolist()  # where the move turns
    assert q.shape == qd.shape == qdd.shape == (len(times), 10)
    assert np.allclose(q[-1], 0.0)
