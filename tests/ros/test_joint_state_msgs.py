"""Messages to the core's arrays (ros/joint_state_msgs.py): matched by name whatever the order,
in MDH angles; a message that cannot be used is None and one throttled warning of its kind."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from sensor_msgs.msg import JointState

from nao_coop_kinematics.ros.chain_msgs import plan_msg, reference_msg
from nao_coop_kinematics.ros.joint_state_msgs import measured_joint_states, plan_samples, reference_state
from nao_coop_kinematics.ros.throttled_log import ThrottledLog

values = st.floats(min_value=-3.0, max_value=3.0, allow_nan=False)
vectors = st.lists(values, min_size=10, max_size=10).map(np.array)


class Logger:
    def __init__(self):
        self.lines: list[str] = []

    def warning(self, line: str) -> None:
        self.lines.append(line)

    info = warning


class FakeNode:
    def __init__(self):
        self.logger = Logger()

    def get_logger(self):
        return self.logger


def new_log() -> ThrottledLog:
    return ThrottledLog(FakeNode())


@settings(max_examples=50, deadline=None)
@given(q_nao=vectors, qd_nao=vectors, order=st.permutations(range(10)), sec=st.integers(0, 10**6))
def test_a_joint_state_in_any_order_is_the_mdh_arrays(config, q_nao, qd_nao, order, sec):
    names = [config.joint_names[i] for i in order]
    msg = JointState(name=names, position=q_nao[order].tolist(), velocity=qd_nao[order].tolist())
    msg.header.stamp.sec, msg.header.stamp.nanosec = sec, 250_000_000
    log = new_log()
    t, q, qd = measured_joint_states(config, msg, log)
    assert t == sec + 0.25 and log.counts == {}
    assert np.allclose(q, config.from_nao(q_nao), atol=0) and np.allclose(qd, config.rate_from_nao(qd_nao), atol=0)


@pytest.mark.parametrize(
    "change, kind",
    [
        (lambda m: m.name.pop(), "wrong_length"),
        (lambda m: m.velocity.pop(), "wrong_length"),
        (lambda m: m.name.__setitem__(0, "Nope"), "unknown_names"),
        (lambda m: m.name.__setitem__(0, m.name[1]), "duplicated_names"),
        (lambda m: m.position.__setitem__(3, math.nan), "not_finite"),
        (lambda m: m.velocity.__setitem__(3, math.inf), "not_finite"),
    ],
)
def test_a_joint_state_that_cannot_be_used_is_none_and_one_warning(config, change, kind):
    msg = JointState(name=list(config.joint_names), position=[0.1] * 10, velocity=[0.0] * 10)
    change(msg)
    log = new_log()
    for _ in range(3):  # the same problem again: counted, logged once a period
        assert measured_joint_states(config, msg, log, topic="driver/joint_states") is None
    assert log.counts == {f"driver/joint_states/{kind}": 3}
    (line,) = log.node.logger.lines
    assert line.startswith(f"[driver/joint_states/{kind}] driver/joint_states dropped: ") and "\n" not in line


@settings(max_examples=30, deadline=None)
@given(q=vectors, qd=vectors, qdd=vectors, order=st.permutations(range(10)))
def test_a_reference_reads_back_what_chain_msgs_wrote_in_any_name_order(config, q, qd, qdd, order):
    msg = reference_msg(config, 12.5, q, qd, qdd, [False] * 10, 3, 0.0, 1.0)
    msg.name = [msg.name[i] for i in order]
    for field in ("position", "velocity", "acceleration"):
        setattr(msg, field, [getattr(msg, field)[i] for i in order])
    log = new_log()
    t, (q_back, qd_back, qdd_back) = reference_state(config, msg, log)
    assert t == 12.5 and log.counts == {}
    assert np.allclose(q_back, q, atol=1e-12) and np.allclose(qd_back, qd) and np.allclose(qdd_back, qdd)


def test_a_reference_that_cannot_be_used_is_none_and_names_the_field(config):
    q = np.zeros(10)
    msg = reference_msg(config, 1.0, q, q, q, [False] * 10, 0, 0.0, 1.0)
    msg.acceleration = msg.acceleration[:9]
    log = new_log()
    assert reference_state(config, msg, log) is None
    assert log.counts == {"reference/wrong_length": 1}
    assert log.node.logger.lines == [
        "[reference/wrong_length] reference dropped: reference acceleration: 9 values for 10 names"
    ]


@settings(max_examples=20, deadline=None)
@given(start=st.floats(min_value=0.0, max_value=1e4), steps=st.lists(st.floats(1e-3, 0.5), min_size=1, max_size=6))
def test_a_plan_reads_back_at_its_absolute_times(config, start, steps):
    times = start + np.concatenate([[0.0], np.cumsum(steps)])
    rng = np.random.default_rng(len(steps))
    q, qd, qdd = (rng.uniform(-2, 2, (len(times), 10)) for _ in range(3))
    samples = plan_samples(config, plan_msg(config, times, q, qd, qdd), new_log())
    assert [t for t, _ in samples] == pytest.approx(list(times), abs=2e-9)
    for k, (_, (qk, qdk, qddk)) in enumerate(samples):
        assert np.allclose(qk, q[k]) and np.allclose(qdk, qd[k]) and np.allclose(qddk, qdd[k])


def test_a_plan_with_one_bad_point_is_dropped_whole(config):
    q = np.zeros((3, 10))
    msg = plan_msg(config, np.array([0.0, 0.1, 0.2]), q, q, q)
    msg.points[2].positions = msg.points[2].positions[:9].tolist() + [math.nan]
    log = new_log()
    assert plan_samples(config, msg, log) is None
    assert log.counts == {"kinematics/plan/not_finite": 1}
    assert log.node.logger.lines[0].startswith("[kinematics/plan/not_finite] plan dropped: plan positions not finite")
