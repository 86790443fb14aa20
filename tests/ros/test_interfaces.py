"""Through ROS: the generated nao_coop_msgs types cross a process boundary.

Proves the rosidl build and the environment: a peer process publishes a
ClosedChainState and serves SetScheme; this process receives and calls.
"""

from __future__ import annotations

import pathlib
import subprocess
import sys
import time

import pytest
import rclpy
from rclpy.node import Node

from nao_coop_msgs.msg import ActuationScheme, ClosedChainState, SchemeInfo
from nao_coop_msgs.srv import ListSchemes, SetScheme

PEER = pathlib.Path(__file__).with_name("interface_peer.py")


@pytest.fixture
def peer():
    process = subprocess.Popen([sys.executable, str(PEER)])
    yield process
    process.terminate()
    try:
        assert process.wait(timeout=10) == 0
    finally:
        process.kill()


@pytest.fixture
def node():
    rclpy.init()
    client_node = Node("interface_test_client")
    yield client_node
    client_node.destroy_node()
    rclpy.shutdown()


def spin_until(node, predicate, timeout):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and not predicate():
        rclpy.spin_once(node, timeout_sec=0.05)
    return predicate()


def test_message_and_service_cross_processes(peer, node):
    received: list[ClosedChainState] = []
    node.create_subscription(ClosedChainState, "closed_chain_state", received.append, 10)
    assert spin_until(node, lambda: received, 30.0), "no ClosedChainState from the peer"
    state = received[0]
    assert len(state.name) == 10 and state.name[0] == "RShoulderPitch"
    assert list(state.actuated) == [i in (0, 2, 5, 9) for i in range(10)]
    assert state.scheme_sequence == 7 and state.min_singular_value == pytest.approx(0.25)

    client = node.create_client(SetScheme, "set_scheme")
    assert client.wait_for_service(timeout_sec=30.0)
    request = SetScheme.Request(scheme="10100-10001", strictness=SetScheme.Request.STRICT, activate_asap=True)
    request.timeout.sec = 3
    future = client.call_async(request)
    assert spin_until(node, future.done, 30.0)
    response = future.result()
    assert response.ok is True
    assert response.message == "peer got '10100-10001' timeout 3s"
    assert response.active.mask == "10100-10001" and response.active.sequence == 8


def test_interface_definitions():
    assert SetScheme.Request.BEST_EFFORT == 1 and SetScheme.Request.STRICT == 2
    scheme = ActuationScheme(mask="11000-10100", actuated_joint_names=["RShoulderPitch"], paper_number=22, sequence=3)
    assert scheme.sequence == 3
    listing = ListSchemes.Response(schemes=[SchemeInfo(mask="11110-00000", paper_number=1, admissible=True)])
    assert listing.schemes[0].paper_number == 1
    assert hasattr(ListSchemes.Request(), "distinct")
