"""A peer process for test_interfaces: publishes a ClosedChainState and serves SetScheme.

Run as a script by the test; it exits on SIGTERM/SIGINT.
"""

from __future__ import annotations

import sys

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

from nao_coop_kinematics.model.config_io import load_robot_config
from nao_coop_msgs.msg import ClosedChainState
from nao_coop_msgs.srv import SetScheme

NAMES = list(load_robot_config().joint_names)  # NAO's names, from config/


class InterfacePeer(Node):
    def __init__(self) -> None:
        super().__init__("interface_peer")
        self.publisher = self.create_publisher(ClosedChainState, "closed_chain_state", 10)
        self.service = self.create_service(SetScheme, "set_scheme", self.on_set_scheme)
        self.timer = self.create_timer(0.05, self.publish)
        self.sequence = 7

    def publish(self) -> None:
        msg = ClosedChainState()
        msg.stamp = self.get_clock().now().to_msg()
        msg.name = NAMES
        msg.position = [0.1 * i for i in range(10)]
        msg.velocity = [0.0] * 10
        msg.acceleration = [0.0] * 10
        msg.actuated = [i in (0, 2, 5, 9) for i in range(10)]
        msg.scheme_sequence = self.sequence
        msg.closure_residual = 1e-12
        msg.min_singular_value = 0.25
        self.publisher.publish(msg)

    def on_set_scheme(self, request: SetScheme.Request, response: SetScheme.Response) -> SetScheme.Response:
        response.ok = request.strictness in (SetScheme.Request.STRICTNESS_DEFAULT, SetScheme.Request.STRICT)
        response.message = f"peer got {request.scheme!r} timeout {request.timeout.sec}s"
        response.active.mask = request.scheme
        response.active.sequence = self.sequence + 1
        response.active.paper_number = 41
        return response


def main() -> int:
    rclpy.init()
    node = InterfacePeer()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
