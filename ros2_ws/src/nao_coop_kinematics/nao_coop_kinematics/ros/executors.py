"""The executors a node can run on: rclpy's EventsExecutor (the critical path's default: a
third of the classic executor's CPU per message) or the classic SingleThreadedExecutor.

The EventsExecutor of the rclpy 7.1.6 PyPI wheel must never wait without a deadline: built
against glibc 2.28, its untimed wait (``spin()``, ``spin_once()`` with no timeout) turns an
infinite steady-clock deadline into a time in the past and busy-loops, starving every
callback. :func:`spin_executor` always spins it with a finite timeout (an event still wakes
it at once; the timeout only bounds an idle wait).
"""

from __future__ import annotations

import rclpy
from rclpy.executors import Executor, SingleThreadedExecutor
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
