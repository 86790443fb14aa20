"""The composed loop's hand-over (nodes/in_process.py, control_loop.hand_over), with both nodes
built in this process: in real time a state reaches the controller, and its command the driver,
within the driver's step, the command checked as one from DDS; the DDS copies that follow are
skipped. In lock-step nothing is handed over."""

from __future__ import annotations

import time

import numpy as np
import pytest
import rclpy
from builtin_interfaces.msg import Time
from conftest import REPO
from rclpy.executors import SingleThreadedExecutor

from nao_coop_dynamics.nodes.control_loop import hand_over
from nao_coop_dynamics.nodes.controller import Controller
from nao_coop_dynamics.nodes.in_process import Command, Stamp, command_key
from nao_coop_dynamics.nodes.sim_driver import SimDriver
from nao_coop_msgs.msg import ClosedChainState, EffortCommand


def build(mode: str) -> tuple[Controller, SimDriver]:
    rclpy.init(args=["--ros-args", "--params-file", str(REPO / "config" / "suite.yaml"), "-p", f"mode:={mode}"])
    controller, driver = Controller(), SimDriver()
    hand_over([controller, driver])
    return controller, driver


@pytest.fixture
def nodes():
    built: list = []

    def make(mode: str) -> list:
        built.extend(build(mode))
        return built

    yield make
    for node in built:
        node.destroy_node()
    rclpy.try_shutdown()


def hold_reference(controller: Controller, driver: SimDriver) -> None:
    """The arms held where they are, from now on for a minute."""
    now = controller.get_clock().now().nanoseconds * 1e-9
    c = controller.config
    for t in (now - 0.1, now + 60.0):
        controller.on_reference(
            ClosedChainState(
                stamp=Time(sec=int(t), nanosec=int((t % 1) * 1e9)),
                name=list(c.joint_names),
                position=list(c.to_nao(driver.stepper.q)),
                velocity=[0.0] * 10,
                acceleration=[0.0] * 10,
            )
        )


def spin_for(seconds: float, *nodes) -> None:
    executor = SingleThreadedExecutor()
    for node in nodes:
        executor.add_node(node)
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.02)
    executor.shutdown()


def published_commands(controller: Controller) -> int:
    return controller.command_pub.count


def test_in_real_time_the_command_is_at_the_driver_when_its_step_returns(nodes):
    controller, driver = nodes("realtime")
    assert driver.local_readers == [controller.intake.handed_over]
    assert controller.command_sink == driver.take_local_command
    hold_reference(controller, driver)
    driver.realtime_step()  # the state out, the cycle, the command back: one call
    assert driver.command is not None and driver.round_trips.count == 1 and published_commands(controller) == 1
    # the driver's timer steps too now: every state answered once, every command taken once (the
    # DDS copies of both skipped, also those the executor takes after the next step)
    spin_for(0.5, controller, driver)
    assert driver.joint_pub.count >= 30
    assert published_commands(controller) == driver.joint_pub.count == driver.round_trips.count
    # the driver checked each as from DDS: the torque on the scheme's motors only, within the peak
    tau = driver.command[1]
    assert np.all(tau[np.setdiff1d(np.arange(10), driver.protocol.applied.scheme.actuated)] == 0.0)
    assert np.all(np.abs(tau) <= driver.robot.config.peak_torque)
    assert not any(k.startswith("dropped") for k in controller.health.values())
    assert not any(k.startswith("dropped") for k in driver.health.values())


def test_a_handed_command_is_still_checked_and_only_its_own_copy_skipped(nodes):
    controller, driver = nodes("realtime")
    stamp = driver.now_stamp()
    names = list(driver.robot.joint_names)
    wrong = Command(names, np.ones(10), Stamp(stamp.sec, stamp.nanosec), driver.protocol.applied.sequence + 5)
    driver.take_local_command(wrong)
    assert driver.command is None  # a scheme the driver does not apply: dropped, as from DDS
    assert driver.health.values().get("dropped controller/commands/wrong_sequence") == 1
    # another command (another sequence) over DDS is not mistaken for the handed one's copy
    other = EffortCommand(
        joint_states_stamp=stamp, scheme_sequence=driver.protocol.applied.sequence, name=names, effort=[0.1] * 10
    )
    assert command_key(other) != command_key(wrong)
    driver.on_command_topic(other)
    assert driver.command is not None


def test_in_lock_step_nothing_is_handed_over(nodes):
    controller, driver = nodes("lockstep")
    assert driver.local_readers == [] and controller.command_sink is None
