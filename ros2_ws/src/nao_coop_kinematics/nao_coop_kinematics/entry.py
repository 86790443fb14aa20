"""Console-script entry points that import the node only when called, so that a SIGINT
arriving while the heavy modules load (numpy, Pinocchio, rclpy) is a clean exit too."""
from __future__ import annotations


def kinematics() -> int:
    try:
        from .kinematics_node import main
    except KeyboardInterrupt:
        return 0
    return main()


def scene() -> int:
    try:
        from .ros.scene_node import main
    except KeyboardInterrupt:
        return 0
    return main()
