"""``ros2 run nao_coop_dynamics control_loop``: the driver and the controller composed in one
process, on one executor, as ros2_control runs its controllers beside the hardware interface.

The two nodes are the ``sim_driver`` and ``controller`` nodes unchanged (their names, topics,
parameters and services): only the process is shared. Fast DDS delivers a message between
readers and writers of one process in the publishing thread (no shared-memory hop, no
listener thread to wake), so a joint_states reaches the controller when the driver's step
returns, and its command the driver when the cycle returns; the other nodes still get both over
DDS. The controller is built first so that its subscriptions exist when the driver counts its
listeners (``start_subscribers``). The process takes the higher ``realtime_priority`` and the
lower ``niceness`` of the two, and runs on the controller's ``executor``. A ``-p`` on its command
line reaches both nodes: per-node values go in a params file's ``/**/controller`` and
``/**/sim_driver`` sections.
"""

from __future__ import annotations

from nao_coop_kinematics.ros.runner import run_nodes

from .controller import Controller
from .sim_driver import SimDriver


def main(args=None) -> int:
    return run_nodes([("controller", Controller), ("sim_driver", SimDriver)], args)


if __name__ == "__main__":
    raise SystemExit(main())
