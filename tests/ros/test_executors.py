"""The executors of ros/executors.py: the EventsExecutor runs callbacks (the wheel's untimed
wait would starve them) and both kinds stop on shutdown."""

from __future__ import annotations

import threading
import time

import pytest
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

from nao_coop_kinematics.ros.executors import EXECUTORS, make_executor, spin_executor

from .harness import wait_for


def spin_until_shutdown(executor) -> None:
    try:
        spin_executor(executor, idle_timeout=0.2)
    except ExternalShutdownException:  # how a spin ends on rclpy's shutdown, as in run_node
        pass


@pytest.mark.parametrize("kind", EXECUTORS)
def test_a_100_hz_timer_ticks_and_the_executor_stops_on_shutdown(kind):
    rclpy.init()
    try:
        node = Node("executor_probe")
        ticks = []
        node.create_timer(0.01, lambda: ticks.append(time.monotonic()))
        executor = make_executor(kind)
        executor.add_node(node)
        thread = threading.Thread(target=spin_until_shutdown, args=(executor,), daemon=True)
        thread.start()
        wait_for(lambda: len(ticks) >= 50, 10, f"50 ticks of the {kind} executor")
        assert ticks[49] - ticks[0] < 1.0, f"{kind}: 50 ticks in {ticks[49] - ticks[0]:.2f} s"
    finally:
        rclpy.try_shutdown()
    thread.join(timeout=5.0)
    assert not thread.is_alive(), f"{kind}: still spinning after the shutdown"


def test_an_unknown_executor_is_a_value_error():
    with pytest.raises(ValueError, match="events, single_threaded"):
        make_executor("multi")


def test_a_blocking_callback_on_a_spin_thread_leaves_the_main_executor_running():
    from nao_coop_kinematics.ros.executors import SpinThread

    rclpy.init()
    try:
        main, side = Node("executor_main"), Node("executor_side")
        ticks, blocked, release = [], threading.Event(), threading.Event()

        def block():  # as a switch waiting for the driver: the main node's callbacks must go on
            blocked.set()
            release.wait(timeout=30.0)

        side.create_timer(0.01, block)
        main.create_timer(0.01, lambda: ticks.append(blocked.is_set()))
        spinner = SpinThread(side)
        executor = make_executor("events")
        executor.add_node(main)
        thread = threading.Thread(target=spin_until_shutdown, args=(executor,), daemon=True)
        thread.start()
        wait_for(lambda: sum(ticks) >= 50, 10, lambda: f"50 ticks while the side node was blocked ({sum(ticks)})")
        assert blocked.is_set()
        release.set()
        spinner.stop(timeout=3.0)
        assert not spinner.thread.is_alive()
    finally:
        rclpy.try_shutdown()
    thread.join(timeout=5.0)
    assert not thread.is_alive()
