"""``nao-coop watch`` (tools/watch.py): the screen from the last messages (pure), rates over the
last window, and the live loop drawing what it receives until Ctrl-C."""

from __future__ import annotations

import io

import pytest
import rclpy
from hypothesis import given
from hypothesis import strategies as st
from rclpy.node import Node
from sensor_msgs.msg import JointState

from nao_coop_dynamics.tools.watch import RATE_WINDOW, WatchState, render, watch
from nao_coop_kinematics.ros.qos import LATCHED


@given(st.lists(st.floats(0.0, 10.0), max_size=50), st.floats(0.0, 12.0))
def test_a_rate_counts_the_arrivals_of_the_last_window(arrivals, now):
    state = WatchState()
    for t in sorted(arrivals):
        state.note("joint_states", JointState(), t)
    recent = [t for t in sorted(arrivals) if now - t <= RATE_WINDOW]
    rate = state.rate("joint_states", now)
    if len(recent) > 1 and recent[-1] > recent[0]:
        assert rate == pytest.approx((len(recent) - 1) / (recent[-1] - recent[0]))
    else:
        assert rate == 0.0
    assert state.rate("controller/status", now) == 0.0 and state.received == bool(arrivals)


def test_the_joints_are_listed_with_their_efforts_and_ages():
    state = WatchState()
    state.note("joint_states", JointState(name=["RShoulderPitch", "LWristYaw"], position=[0.5, -1.25]), 3.0)
    screen = render(state, 4.5)
    assert "joint_states            0.0 Hz, 1.5 s ago" in screen
    assert "  RShoulderPitch     0.5000 rad    0.0000 N m" in screen  # no effort yet: zeros
    assert "  LWristYaw         -1.2500 rad    0.0000 N m" in screen
    assert "controller          (no controller/status yet)" in screen
    assert "singularity margin  (no kinematics/status yet)" in screen


def test_joint_states_awaited_after_the_scheme_say_that_the_driver_waits_for_the_suite():
    from nao_coop_msgs.msg import ActuationScheme

    state = WatchState()
    assert "joint_states        (none yet)" in render(state, 0.0)
    state.note("actuation_scheme", ActuationScheme(mask="10100-10001", paper_number=41), 0.0)
    assert "(none yet: the driver starts once every node of the suite listens)" in "\n".join(render(state, 1.0))
    state.note("joint_states", JointState(name=["RShoulderPitch"], position=[0.5]), 1.0)
    assert "none yet" not in "\n".join(render(state, 1.0))


def test_watch_screen_from_messages():
    from nao_coop_msgs.msg import ActuationScheme, ControllerStatus, KinematicsStatus

    state = WatchState()
    assert not state.received and "no actuation_scheme yet" in "\n".join(render(state, 0.0))
    state.note(
        "actuation_scheme",
        ActuationScheme(mask="10100-10001", paper_number=41, sequence=2, actuated_joint_names=["RShoulderPitch"]),
        0.0,
    )
    for k in range(101):  # 100 Hz for one second
        state.note(
            "controller/status",
            ControllerStatus(
                eta=1.5, tracking_error=2e-3, saturated=k == 100, saturated_joints=["LWristYaw"] if k == 100 else []
            ),
            k * 0.01,
        )
    state.note(
        "kinematics/status", KinematicsStatus(min_singular_value=5e-3, nearest_singularity="serial", valid=True), 1.0
    )
    screen = "\n".join(render(state, 1.0))
    assert "no. 41 10100-10001" in screen and "switch 2" in screen
    assert "100.0 Hz" in screen and "2.000e-03 rad" in screen and "1.5 N^2 m^2 s" in screen
    assert "SATURATED: LWristYaw" in screen and "WARNING: near a singularity" in screen
    assert state.rate("controller/status", 10.0) == 0.0  # nothing in the last window


def test_watch_and_set_scheme_show_a_redundant_scheme_and_its_internal_wrench():
    from nao_coop_dynamics.tools.set_scheme import describe
    from nao_coop_msgs.msg import ActuationScheme, ControllerStatus
    from nao_coop_msgs.srv import SetScheme

    five = ActuationScheme(mask="10110-10001", paper_number=0, sequence=3, actuated_joint_names=["RShoulderPitch"])
    assert describe(SetScheme.Response(ok=True, active=five)).startswith("ok: active scheme 10110-10001 (5 motors)")
    state = WatchState()
    state.note("actuation_scheme", five, 0.0)
    status = ControllerStatus(qp_status="solved")
    status.internal_wrench = [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    status.internal_wrench_missing = [0.25, 0.0, 0.0, 0.0, -0.5, 0.0]
    state.note("controller/status", status, 0.0)
    screen = "\n".join(render(state, 0.0))
    assert "10110-10001 (5 motors)" in screen and "QP solved; target missed by 0.5" in screen
    status.internal_wrench_missing = [float("nan")] * 6
    state.note("controller/status", status, 0.01)
    assert "no target" in "\n".join(render(state, 0.01))
    state.note("controller/status", ControllerStatus(qp_status="not_used"), 0.02)  # 4 motors: no line
    assert "internal wrench" not in "\n".join(render(state, 0.02))


class StopWhen(io.StringIO):
    """A terminal that presses Ctrl-C once a screen shows ``text``."""

    def __init__(self, text: str):
        super().__init__()
        self.text, self.writes = text, []

    def write(self, s: str) -> int:
        self.writes.append(s)
        if self.text in s:
            raise KeyboardInterrupt
        return super().write(s)


@pytest.mark.parametrize("plain", [True, False], ids=["plain", "in place"])
def test_the_live_loop_draws_what_the_suite_publishes_until_ctrl_c(plain):
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = Node("watch_test_publisher", context=context)
        from nao_coop_msgs.msg import ActuationScheme

        publisher = node.create_publisher(ActuationScheme, "actuation_scheme", LATCHED)
        publisher.publish(ActuationScheme(mask="10100-10001", paper_number=41, sequence=3))
        stream = StopWhen("no. 41 10100-10001")
        # the latched scheme reaches it once discovered; Ctrl-C then (the duration is a deadline)
        assert watch(60.0, 0.05, plain, stream) == 0
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
    assert "no. 41 10100-10001" in stream.writes[-1]
    if plain:
        assert all(w.endswith("\n\n") and "\x1b" not in w for w in stream.writes)
    else:  # each screen goes back up over the last one's lines
        assert stream.writes[0].startswith("\x1b[J")
        for before, after in zip(stream.writes, stream.writes[1:]):
            assert after.startswith(f"\x1b[{before.count(chr(10))}F\x1b[J")
