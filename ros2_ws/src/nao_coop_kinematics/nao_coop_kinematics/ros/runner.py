"""Running one node: init, spin until SIGINT or SIGTERM, shut down cleanly."""

from __future__ import annotations

import gc
import signal
import time
from collections.abc import Callable

import rclpy
from rclpy.impl.implementation_singleton import rclpy_implementation
from rclpy.node import Node

from .executors import make_executor, spin_executor
from .realtime import request_niceness, request_realtime


def run_node(node_factory: Callable[[], Node], args: list[str] | None = None) -> int:
    """Init, build the node, spin until SIGINT or SIGTERM, shut down cleanly.

    Args:
        node_factory: builds the node; a ValueError from it is a bad parameter. The node's
            ``executor`` parameter, when it declares one, chooses the executor (default: the
            classic single-threaded one).
        args: command-line arguments (``--ros-args ...``); default ``sys.argv``.

    Returns:
        The exit code: 0, or 2 for a bad parameter or ROS argument (one line, no traceback).
    """
    try:
        rclpy.init(args=args)  # rclpy handles SIGINT and SIGTERM: both shut the context down
    except rclpy_implementation.RCLError as error:  # e.g. --params-file of a missing file
        # rcl's message ends with its source locations (", at /project/src/...")
        print(f"error: bad ROS arguments: {str(error).split(', at /')[0]}", flush=True)
        return 2
    try:
        node = node_factory()
    except ValueError as error:
        print(f"error: {error}", flush=True)
        rclpy.try_shutdown()
        return 2
    except KeyboardInterrupt:
        # SIGINT while the node is being built (it is in the graph before its constructor
        # ends: the kinematics node's census takes a moment): a clean exit
        rclpy.try_shutdown()
        return 0
    except Exception:
        if rclpy.ok():
            raise
        return 0  # the context was shut down by a signal during start-up
    executor = None
    try:
        if not rclpy.ok():
            pass  # a signal arrived while the node was starting: stop at once, cleanly
        else:
            kind = node.get_parameter("executor").value if node.has_parameter("executor") else "single_threaded"
            # rclpy's logger looks its caller up (inspect) at every call: the first lookup walks
            # every loaded module, tens of ms; paid here, not in the first cycle that logs
            node.get_logger().info(f"running on the {kind} executor")
            for name, request in (("realtime_priority", request_realtime), ("niceness", request_niceness)):
                if node.has_parameter(name):
                    line = request(node.get_parameter(name).value)
                    if "refused" in line:
                        node.get_logger().warning(line)
                    elif line:
                        node.get_logger().info(line)
            # what start-up allocated is never collected again: no collection pause in a cycle
            gc.collect()
            gc.freeze()
            executor = make_executor(kind)
            executor.add_node(node)
            spin_executor(executor)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    except Exception:  # a callback caught by the shutdown (its context is gone): not an error
        # rclpy's signal handler may still be shutting the context down: give it a moment
        time.sleep(0.2)
        if rclpy.ok():
            raise
    finally:
        # a second signal during the clean-up must not interrupt it (a bag being finished)
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        closer = getattr(node, "close", None)
        if closer is not None:
            closer()
        health = getattr(node, "health", None)
        if health is not None:
            print(f"{node.get_name()}: {health.report()}", flush=True)
        if executor is not None:
            # first: destroy_node waits until no executor uses the node, and the events
            # executor holds it until it is shut down (a hang seen in CI, killed after 15 s)
            executor.shutdown(timeout_sec=2.0)
        try:
            node.destroy_node()
        finally:
            _try_shutdown()
    return 0


def _try_shutdown() -> None:
    """rclpy.try_shutdown, when rclpy's signal handler may be shutting the context down at the
    same moment (then rcl says it is already shut down: done, not an error)."""
    try:
        rclpy.try_shutdown()
    except Exception:
        if rclpy.ok():
            raise
