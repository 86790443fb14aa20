"""The executors a node can run on: rclpy's EventsExecutor (the critical path's default: a
third of the classic executor's CPU per message) or the classic SingleThreadedExecutor.

The EventsExecutor of the rclpy 7.1.6 PyPI wheel must never wait without a deadline: built
against glibc 2.28, its untimed wait (``spin()``, ``spin_once()`` with no timeout) turns an
infinite steady-clock deadline into a time in the past and busy-loops, starving every
callback. :func:`spin_executor` always spins it with a finite timeout (an event still wakes
it at once; the timeout only bounds an idle wait).
"""

from __future__ import annotations

import threading

import rclpy
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.experimental import EventsExecutor
from rclpy.task import Future

EXECUTORS = ("events", "single_threaded")


def make_executor(kind: str):
    """A new executor of ``kind`` (one of :data:`EXECUTORS`)."""
    if kind == "events":
        return EventsExecutor()
    if kind == "single_threaded":
        return SingleThreadedExecutor()
    raise ValueError(f"executor must be one of {', '.join(EXECUTORS)}, got {kind!r}")


def spin_executor(executor, idle_timeout: float = 1.0) -> None:
    """Run callbacks until the context shuts down (SIGINT: KeyboardInterrupt; SIGTERM:
    rclpy's ExternalShutdownException, both for the caller)."""
    if isinstance(executor, Executor):
        executor.spin()  # the classic executors wait correctly
        return
    never = Future()  # never done: each call runs callbacks for up to idle_timeout
    while rclpy.ok():
        executor.spin_until_future_complete(never, timeout_sec=idle_timeout)


class SpinThread:
    """A node spun by a SingleThreadedExecutor on a thread of its own, beside the node the
    process spins: for callbacks that block (a service that waits for another node's answer)
    while the main node's stream callbacks keep running on their own executor.

    Args:
        node: the node to spin; its callbacks run on this thread only.
    """

    def __init__(self, node):
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(node)
        self.thread = threading.Thread(target=self.run, name=f"{node.get_name()}_spin", daemon=True)
        self.thread.start()

    def run(self) -> None:
        try:
            self.executor.spin()
        except ExternalShutdownException:  # rclpy's shutdown (SIGINT, SIGTERM): the end
            pass
        except Exception:  # the context shut down between two waits (rclpy's RCLError): the end too
            if rclpy.ok():
                raise

    def stop(self, timeout: float = 2.0) -> None:
        """Stop spinning and wait for the thread (a callback under way ends first)."""
        self.executor.shutdown(timeout_sec=timeout)
        self.thread.join(timeout)
