"""``ros2 run nao_coop_dynamics control_loop``: the driver and the controller composed in one
process, on one executor, as ros2_control runs its controllers beside the hardware interface.

The two nodes are the ``sim_driver`` and ``controller`` nodes (their names, topics,
parameters and services): only the process is shared. Fast DDS delivers a message between
readers and writers of one process in the publishing thread (no shared-memory hop, no
listener thread to wake), so a joint_states reaches the controller when the driver's step
returns, and its command the driver when the cycle returns; the other nodes still get both over
DDS.

In real time the two also hand each other their messages in-process before they publish them
(nodes/in_process.py), as ros2_control's loop reads, updates and writes in one thread: on one
executor the controller's callback could otherwise start only once the driver's publish to every
reader had returned (a shared-memory hand-off per reader process, about 0.25 ms with the suite's
six), and the command reach the driver only after the controller's status was out.

The controller is built first so that its subscriptions exist when the driver counts its
listeners (``start_subscribers``). The process takes the higher ``realtime_priority`` and the
lower ``niceness`` of the two, and runs on the controller's ``executor``. A ``-p`` on its command
line reaches both nodes: per-node values go in a params file's ``/**/controller`` and
``/**/sim_driver`` sections.
"""

from __future__ import annotations

from nao_coop_dynamics.nodes.controller import Controller
from nao_coop_dynamics.nodes.sim_driver import SimDriver
from nao_coop_kinematics.ros.runner import run_nodes


def hand_over(nodes: list) -> None:
    """In real time: each state to the controller, each command back to the driver, in-process."""
    controller, driver = nodes
    if driver.mode != "realtime":
        return  # lock-step: the controller's clock is /clock, not taken yet when a state is handed
    driver.add_local_reader(controller.intake.handed_over)
    controller.command_sink = driver.take_local_command
    driver.get_logger().info("joint_states and commands handed over in-process, then published")


def main(args=None) -> int:
    return run_nodes([("controller", Controller), ("sim_driver", SimDriver)], args, wire=hand_over)


if __name__ == "__main__":
    raise SystemExit(main())
