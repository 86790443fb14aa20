"""The QoS profiles of the suite's topics and services."""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# The scheme in force: late joiners get the last one.
LATCHED = QoSProfile(
    depth=1,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
    reliability=ReliabilityPolicy.RELIABLE,
    history=HistoryPolicy.KEEP_LAST,
)
# Its subscribers: deep, so that a burst (bad ones among them) hides no announcement from a
# node the scheduler leaves waiting (see DEEP_INPUT).
LATCHED_IN = QoSProfile(
    depth=1000,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
    reliability=ReliabilityPolicy.RELIABLE,
    history=HistoryPolicy.KEEP_LAST,
)
# Streams: reliable, a few samples of slack (the controller buffers the reference).
STREAM = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
# The inputs of a niced node (the kinematics node's states and goals): a KEEP_LAST queue drops
# its oldest samples unseen when the node is not scheduled for a while on a loaded machine, and a
# lost goal is never answered; 1000 hold half a second of the bad-input flood (2 kHz, issue 6).
# The controller takes its joint_states so too, and the driver its commands: a stale one is dropped at once.
DEEP_INPUT = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
# A stream taken in batches (ros/batched_streams.py): the depth holds a batch of 20 ms at 5 kHz
# (the highest rate) twice over.
BATCHED_STREAM = QoSProfile(depth=200, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
# The reference: kept for late joiners too (a controller matched after the first samples
# were streamed would otherwise wait for them forever in lock-step, where time stands still).
REFERENCE = QoSProfile(
    depth=200,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
    reliability=ReliabilityPolicy.RELIABLE,
    history=HistoryPolicy.KEEP_LAST,
)
# Its subscribers (the controller, the manager): as deep as DEEP_INPUT, for the same reason.
REFERENCE_IN = QoSProfile(
    depth=1000,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
    reliability=ReliabilityPolicy.RELIABLE,
    history=HistoryPolicy.KEEP_LAST,
)
# Services: every request queued, so that a burst is answered, not lost (the default keeps 10).
SERVICE = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_ALL)
