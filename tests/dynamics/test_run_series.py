"""A run's series from the committed sample bag (the demo plot drawn from it: tests/dynamics/test_demo_plot.py)."""

from __future__ import annotations

import pathlib

import numpy as np
import pytest

from nao_coop_dynamics.bags.reader import read_messages
from nao_coop_dynamics.bags.series import run_series

SAMPLE = pathlib.Path(__file__).resolve().parents[2] / "bags" / "sample_lockstep"


@pytest.fixture(scope="module")
def messages():
    return list(read_messages(SAMPLE))


@pytest.fixture(scope="module")
def series(messages, config):
    return run_series(messages, config.joint_names)


def test_segments_cover_the_run_in_order(series, messages):
    applied = [m for t, _, m in messages if t.endswith("sim_driver/applied_scheme")]
    assert [s.mask for s in series.segments] == [m.mask for m in sorted(applied, key=lambda m: m.sequence)]
    assert series.segments[0].start == 0.0 and series.segments[-1].end == pytest.approx(series.t[-1])
    for a, b in zip(series.segments, series.segments[1:]):
        assert a.end == b.start and a.start <= a.end
    for segment in series.segments:
        middle = 0.5 * (segment.start + segment.end)
        assert series.segment_at(middle) == segment


def test_arrays_are_the_recorded_values(series, messages, config):
    joints = [m for t, _, m in messages if t == "/joint_states"]
    assert len(series.t) == len({(m.header.stamp.sec, m.header.stamp.nanosec) for m in joints})
    assert np.all(np.diff(series.t) > 0)
    last = joints[-1]
    assert np.allclose(series.q[-1], np.array(last.position)[[list(last.name).index(n) for n in config.joint_names]])
    status = [m for t, _, m in messages if t == "/controller/status"]
    assert series.eta[-1] == pytest.approx(max(m.eta for m in status))
    assert len(series.ref_t) and series.ref_q.shape == (len(series.ref_t), 10)
    actuated = {j for s in series.segments for j in range(10) if s.mask.replace("-", "")[j] == "1"}
    assert series.actuated_ever() == sorted(actuated)


def test_no_joint_states_is_refused(config):
    with pytest.raises(ValueError, match="joint_states"):
        run_series([], config.joint_names)
