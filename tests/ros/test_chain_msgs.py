"""The core's arrays as the suite's messages (ros/chain_msgs.py): NAO's names and convention,
stamps to the nanosecond, a plan's times relative to its first; CDR carries them unchanged."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from rclpy.serialization import deserialize_message, serialize_message
from trajectory_msgs.msg import JointTrajectory

from nao_coop_kinematics.ros.chain_msgs import plan_msg, reference_msg
from nao_coop_kinematics.ros.stamps import stamp_seconds
from nao_coop_msgs.msg import ClosedChainState

values = st.floats(min_value=-10.0, max_value=10.0, allow_nan=False)
vectors = st.lists(values, min_size=10, max_size=10).map(np.array)


@settings(max_examples=50, deadline=None)
@given(
    t=st.floats(min_value=0.0, max_value=1e5),
    q=vectors,
    qd=vectors,
    qdd=vectors,
    actuated=st.lists(st.booleans(), min_size=10, max_size=10),
    sequence=st.integers(min_value=0, max_value=2**32 - 1),
    residual=st.floats(min_value=0.0, max_value=1.0),
    sigma=st.floats(min_value=0.0, max_value=10.0),
)
def test_a_reference_sample_is_the_arrays_in_nao_s_convention_through_cdr(
    config, t, q, qd, qdd, actuated, sequence, residual, sigma
):
    msg = deserialize_message(
        serialize_message(reference_msg(config, t, q, qd, qdd, actuated, sequence, residual, sigma)), ClosedChainState
    )
    assert list(msg.name) == config.joint_names
    assert np.array_equal(msg.position, config.to_nao(q))
    assert np.array_equal(msg.velocity, config.rate_to_nao(qd))
    assert np.array_equal(msg.acceleration, config.rate_to_nao(qdd))
    # back to MDH: the arrays the reference was made of
    assert np.allclose(config.from_nao(np.array(msg.position)), q, atol=1e-12)
    assert np.allclose(config.rate_from_nao(np.array(msg.velocity)), qd, atol=0)
    assert list(msg.actuated) == actuated and msg.scheme_sequence == sequence
    assert (msg.closure_residual, msg.min_singular_value) == (residual, sigma)
    assert abs(stamp_seconds(msg.stamp) - t) <= 1e-9


@settings(max_examples=30, deadline=None)
@given(
    start=st.floats(min_value=0.0, max_value=1e4),
    steps=st.lists(st.floats(min_value=1e-3, max_value=0.5), min_size=1, max_size=8),
    data=st.data(),
)
def test_a_plan_is_stamped_at_its_first_time_the_others_relative(config, start, steps, data):
    times = start + np.concatenate([[0.0], np.cumsum(steps)])
    n = len(times)
    q, qd, qdd = (np.array(data.draw(st.lists(vectors, min_size=n, max_size=n))) for _ in range(3))
    msg = deserialize_message(serialize_message(plan_msg(config, times, q, qd, qdd)), JointTrajectory)
    assert list(msg.joint_names) == config.joint_names and len(msg.points) == n
    assert abs(stamp_seconds(msg.header.stamp) - times[0]) <= 1e-9
    assert stamp_seconds(msg.points[0].time_from_start) == 0.0
    for k, point in enumerate(msg.points):
        assert stamp_seconds(point.time_from_start) == pytest.approx(times[k] - times[0], abs=1e-9)
        assert np.array_equal(point.positions, config.to_nao(q[k]))
        assert np.array_equal(point.velocities, config.rate_to_nao(qd[k]))
        assert np.array_equal(point.accelerations, config.rate_to_nao(qdd[k]))
