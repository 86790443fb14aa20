"""nodes/recorder.py: a signal while the recorder is still starting, once its readers are in the
graph, loses nothing: the bag is finished with what the readers hold. (The runner never gets a
node whose constructor was interrupted to close; rclpy's first log line alone takes tens of ms,
and a loaded machine once delivered a SIGINT there: an empty bag without metadata.yaml.)"""

from __future__ import annotations

import pytest
import rclpy
from rclpy.duration import Duration
from rclpy.impl.rcutils_logger import RcutilsLogger
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from nao_coop_dynamics.bags.reader import verify
from nao_coop_dynamics.nodes.recorder import Recorder

from .harness import wait_for


def test_a_sigint_at_the_start_up_log_line_still_finishes_the_bag(tmp_path, monkeypatch):
    bag = tmp_path / "interrupted"
    rclpy.init(args=["--ros-args", "-p", f"output:={bag}", "-p", "batch_period:=0.1"])
    try:
        probe = Node("startup_probe")
        publisher = probe.create_publisher(
            JointState, "joint_states", QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        )
        original = RcutilsLogger.info

        def interrupted(logger, message, *args, **kwargs):
            if "recording to" not in str(message):
                return original(logger, message, *args, **kwargs)
            # the readers are in the graph: messages reach them, then the signal lands here
            wait_for(lambda: publisher.get_subscription_count() >= 1, 30, "the recorder's reader")
            for k in range(25):
                publisher.publish(JointState(name=["a"], position=[float(k)]))
            assert publisher.wait_for_all_acked(Duration(seconds=30))
            raise KeyboardInterrupt

        monkeypatch.setattr(RcutilsLogger, "info", interrupted)
        with pytest.raises(KeyboardInterrupt):
            Recorder()
    finally:
        rclpy.try_shutdown()
    contents = verify(bag)
    assert contents.metadata_counts.get("/joint_states") == 25
