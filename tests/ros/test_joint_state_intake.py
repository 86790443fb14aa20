"""ros/joint_state_intake.py: the usual message and an unusual one (other order, a frame_id) reach
the cycle as the same MDH state and stamp; a bad one is logged, not cycled; a state handed over
in-process is taken once, its DDS copy skipped, and a state never handed is taken from DDS."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState

from nao_coop_dynamics.ros.joint_state_intake import JointStateIntake

from .test_joint_state_msgs import new_log

angles = st.lists(st.floats(-3.0, 3.0, allow_nan=False), min_size=10, max_size=10).map(np.array)


def data(names, position, velocity, sec: int, frame: str = "") -> bytes:
    msg = JointState(name=list(names), position=list(position), velocity=list(velocity))
    msg.header.stamp.sec, msg.header.stamp.nanosec, msg.header.frame_id = sec, 500_000_000, frame
    return serialize_message(msg)


def intake(config, remembered: int = 4):
    cycles, log = [], new_log()
    taken = JointStateIntake(
        config, lambda t, stamp, q, qd: cycles.append((t, stamp.sec, q.copy(), qd.copy())), log, remembered
    )
    return taken, cycles, log


@settings(max_examples=40, deadline=None)
@given(q=angles, qd=angles, order=st.permutations(range(10)), sec=st.integers(0, 10**6))
def test_the_fast_and_the_normal_parse_give_the_same_state(config, q, qd, order, sec):
    taken, cycles, log = intake(config)
    names = config.joint_names
    taken.delivered(data(names, q, qd, sec))  # the usual shape: the fast parse
    reordered = [names[i] for i in order]
    taken.delivered(data(reordered, q[order], qd[order], sec + 1, frame="odd"))  # deserialized
    assert len(cycles) == 2 and log.counts == {}
    (t0, s0, q0, qd0), (t1, s1, q1, qd1) = cycles
    assert (t0, s0, t1, s1) == (sec + 0.5, sec, sec + 1.5, sec + 1)
    np.testing.assert_array_equal(q0, config.from_nao(q))
    np.testing.assert_array_equal(qd0, config.rate_from_nao(qd))
    np.testing.assert_array_equal(q1, q0)
    np.testing.assert_array_equal(qd1, qd0)


def test_a_bad_state_is_logged_and_not_cycled(config):
    taken, cycles, log = intake(config)
    taken.delivered(data(config.joint_names[:9], np.zeros(9), np.zeros(9), 1))
    assert cycles == [] and sum(log.counts.values()) == 1


def test_a_handed_state_is_taken_once(config):
    taken, cycles, _ = intake(config, remembered=2)
    states = [data(config.joint_names, np.zeros(10), np.zeros(10), s) for s in range(4)]
    taken.handed_over(states[0])
    taken.delivered(states[0])  # its DDS copy
    taken.delivered(states[1])  # never handed over
    assert [c[1] for c in cycles] == [0, 1]
    for s in (2, 3):  # the remembered stamps move on: the oldest is forgotten
        taken.handed_over(states[s])
    taken.delivered(states[0])
    assert [c[1] for c in cycles] == [0, 1, 2, 3, 0]
