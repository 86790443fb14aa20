"""Running nodes: init, spin until SIGINT or SIGTERM, shut down cleanly. One node per process,
or several composed in one process on one executor (run_nodes: the driver and the controller,
whose messages then never leave the process)."""

from __future__ import annotations

import gc
import os
import signal
import sys
import time
from collections.abc import Callable, Sequence

import rclpy
from rclpy.impl.implementation_singleton import rclpy_implementation
from rclpy.node import Node

from nao_coop_kinematics.ros.executors import make_executor, spin_executor
from nao_coop_kinematics.ros.realtime import request_niceness, request_realtime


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
    return run_nodes([("", node_factory)], args)


def run_nodes(
    node_factories: Sequence[tuple[str, Callable[[], Node]]],
    args: list[str] | None = None,
    wire: Callable[[list[Node]], None] | None = None,
) -> int:
    """:func:`run_node` for several nodes composed in one process.

    Args:
        node_factories: (name, factory) pairs, built in this order and spun by one executor (the
            first node's ``executor``; a node asking for another is named in a warning). The
            name prefixes a bad parameter's line when there are several nodes.
        args: command-line arguments (``--ros-args ...``; a ``-p`` reaches every node).
        wire: called with the nodes once all are built, before the spin: what they hand each
            other in-process, beside their topics.

    Returns:
        The exit code: 0, or 2 for a bad parameter of any node or a bad ROS argument. The
        process takes the highest ``realtime_priority`` and the lowest ``niceness`` its nodes
        ask for (a niceness never below the nice value the process was started with; none on
        simulated time: in a lock-step run every node is on the critical path).
    """
    # SIGINT stops the spin through rclpy's own handler, which shuts the context down and wakes
    # the executor, then calls the Python handler: that one must not raise KeyboardInterrupt,
    # which strikes a callback at any bytecode (a plant step cut mid-way: the EventsExecutor
    # logged it FATAL, with a traceback, at Ctrl-C). A SIGINT before rclpy's handler is in: noted.
    signalled: list[int] = []
    signal.signal(signal.SIGINT, lambda signum, frame: signalled.append(signum))
    try:
        rclpy.init(args=args)  # rclpy handles SIGINT and SIGTERM: both shut the context down
        if signalled:
            rclpy.try_shutdown()
    except rclpy_implementation.RCLError as error:  # e.g. --params-file of a missing file
        # rcl's message ends with its source locations (", at /project/src/...")
        print(f"error: bad ROS arguments: {str(error).split(', at /')[0]}", flush=True)
        return 2
    nodes: list[Node] = []
    name = ""  # of the node being built: a bad parameter's line names it
    try:
        for label, factory in node_factories:
            name = label
            nodes.append(factory())
        if wire is not None:
            wire(nodes)
    except ValueError as error:
        print(f"error: {name + ': ' if len(node_factories) > 1 else ''}{error}", flush=True)
        _close(nodes)  # those built before it: a thread of theirs must not outlive the process's end
        _destroy(nodes)
        rclpy.try_shutdown()
        return 2
    except KeyboardInterrupt:
        # SIGINT while a node is being built (it is in the graph before its constructor
        # ends: the kinematics node's census takes a moment): a clean exit
        _close(nodes)
        _destroy(nodes)
        rclpy.try_shutdown()
        return 0
    except Exception:
        if rclpy.ok():
            raise
        return 0  # the context was shut down by a signal during start-up
    first = nodes[0]
    executor = None
    try:
        if not rclpy.ok():
            pass  # a signal arrived while the node was starting: stop at once, cleanly
        else:
            kind = first.get_parameter("executor").value if first.has_parameter("executor") else "single_threaded"
            # rclpy's logger looks its caller up (inspect) at every call: the first lookup walks
            # every loaded module, tens of ms; paid here, not in the first cycle that logs
            composed = f" with {', '.join(n.get_name() for n in nodes[1:])} composed" if len(nodes) > 1 else ""
            first.get_logger().info(f"running on the {kind} executor{composed}")
            for node in nodes[1:]:
                if node.has_parameter("executor") and node.get_parameter("executor").value != kind:
                    first.get_logger().warning(
                        f"{node.get_name()} asks for the {node.get_parameter('executor').value} executor: "
                        f"composed, it runs on {first.get_name()}'s ({kind})"
                    )
            _request_scheduling(nodes)
            # what start-up allocated is never collected again: no collection pause in a cycle
            gc.collect()
            gc.freeze()
            executor = make_executor(kind)
            for node in nodes:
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
        _close(nodes)
        for node in nodes:
            health = getattr(node, "health", None)
            if health is not None:
                print(f"{node.get_name()}: {health.report()}", flush=True)
        if executor is not None:
            # first: destroy_node waits until no executor uses the node, and the events
            # executor holds it until it is shut down (a hang seen in CI, killed after 15 s)
            executor.shutdown(timeout_sec=2.0)
        try:
            _destroy(nodes)
        finally:
            _try_shutdown()
    if any(getattr(node, "abandoned_threads", False) for node in nodes):
        # a thread still inside compiled code: finalizing the interpreter under it would abort
        # the process (pthread_exit through C++ frames); everything is closed, so end here
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(0)
    return 0


def _request_scheduling(nodes: list[Node]) -> None:
    """The process's ``realtime_priority`` (the highest its nodes ask for) and ``niceness`` (the
    lowest), each in one line of the first node's log."""
    logger = nodes[0].get_logger()
    simulated = any(n.get_parameter("use_sim_time").value for n in nodes)
    for parameter, request, pick in (("realtime_priority", request_realtime, max), ("niceness", request_niceness, min)):
        asked = [n.get_parameter(parameter).value for n in nodes if n.has_parameter(parameter)]
        if not asked:
            continue
        if parameter == "niceness" and simulated and pick(asked) > 0:
            # lock-step: time waits for every node, each is on the loop's critical path, and
            # one that yields its core slows the whole run (a switch then times out)
            logger.info(f"niceness {pick(asked)} not taken: on simulated time")
            continue
        line = request(pick(asked))
        if "refused" in line:
            logger.warning(line)
        elif line:
            logger.info(line)


def _close(nodes: list[Node]) -> None:
    """Each node's ``close`` (its threads, its bag), the last built first; one that fails is one
    line, and the others still close."""
    for node in reversed(nodes):
        closer = getattr(node, "close", None)
        if closer is None:
            continue
        try:
            closer()
        except Exception as error:  # noqa: BLE001 - the other nodes must still be closed
            print(f"{node.get_name()}: could not close cleanly: {type(error).__name__}: {error}", flush=True)


def _destroy(nodes: list[Node]) -> None:
    for node in nodes:
        node.destroy_node()


def _try_shutdown() -> None:
    """rclpy.try_shutdown, when rclpy's signal handler may be shutting the context down at the
    same moment (then rcl says it is already shut down: done, not an error)."""
    try:
        rclpy.try_shutdown()
    except Exception:
        if rclpy.ok():
            raise
