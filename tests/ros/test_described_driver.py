"""The simulated driver on a described robot (``robot:=NAME``): the URDF's joints on
joint_states, in the description's order, at its closed initial configuration; its masks of
N_first + N_second digits with no Table 2 number; a scheme applied by the first command of its
sequence; the CLIDM's holding torques of the scheme in force keep the plant (exact or MuJoCo from
the URDF) at rest, closed, before and after a switch, which only holds if every torque reaches
its joint; a command naming NAO's joints, or a robot that cannot be loaded, refused in one line."""

from __future__ import annotations

import numpy as np
import pytest
from kinematics.robots import pair
from rclpy.qos import DurabilityPolicy, QoSProfile
from sensor_msgs.msg import JointState

from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_kinematics.closure.pair_closure import PairClosure, closed_initial
from nao_coop_kinematics.ros.qos import LATCHED
from nao_coop_kinematics.runtime.suite_robot import default_scheme, holding_schemes, load_described_robot
from nao_coop_msgs.msg import ActuationScheme, EffortCommand

LATCHED_IN = QoSProfile(depth=50, durability=DurabilityPolicy.TRANSIENT_LOCAL)


class Answerer:
    """The probe as a controller: each joint_states answered with ``effort`` under ``names``."""

    def __init__(self, suite, names, effort):
        self.names, self.effort, self.sequence = list(names), list(effort), 0
        self.states: list[JointState] = []
        self.pub = suite.probe.create_publisher(EffortCommand, "controller/commands", 50)
        suite.probe.create_subscription(JointState, "joint_states", self.answer, 50)

    def answer(self, msg: JointState) -> None:
        self.states.append(msg)
        self.pub.publish(
            EffortCommand(
                stamp=msg.header.stamp,
                joint_states_stamp=msg.header.stamp,
                scheme_sequence=self.sequence,
                name=self.names,
                effort=self.effort,
            )
        )


def holding(p, scheme) -> np.ndarray:
    """The torques that hold the arms at rest at their initial configuration under ``scheme``."""
    z = np.zeros(p.n)
    return PairDynamics(p).inverse(p.q_initial, z, z, tuple(scheme)).tau


@pytest.mark.parametrize(("name", "engine", "drift"), [("so101_pair", "exact", 1e-9), ("baxter", "mujoco", 1e-3)])
def test_the_driver_runs_a_described_robot(suite, name, engine, drift):
    p = closed_initial(pair(name))
    robot = load_described_robot(name)
    start = robot.parse(default_scheme(robot))
    applied = suite.record(ActuationScheme, "sim_driver/applied_scheme", LATCHED_IN)
    answerer = Answerer(suite, p.joint_names, holding(p, start.joints))
    suite.start(
        "nao_coop_dynamics",
        "sim_driver",
        f"robot:={name}",
        f"engine:={engine}",
        "mode:=lockstep",
        "start_subscribers:=1",
        params_file=False,
    )
    suite.wait_for(lambda: len(answerer.states) > 30, 120, "30 lock-step steps")
    first = answerer.states[0]
    assert list(first.name) == list(p.joint_names)
    np.testing.assert_allclose(first.position, p.q_initial, atol=1e-9)
    suite.wait_for(lambda: applied, 30, "the driver's applied scheme")
    assert applied[0].mask == start.mask and applied[0].paper_number == 0
    assert list(applied[0].actuated_joint_names) == [p.joint_names[j] for j in start.actuated]
    # the next easiest scheme to hold, applied by the first command of its sequence (the closed
    # loop tracks within 5 mrad: tests/ros/test_described_control.py)
    other = robot.joint_set(holding_schemes(robot)[1][0])
    announce = suite.probe.create_publisher(ActuationScheme, "actuation_scheme", LATCHED)
    answerer.effort, answerer.sequence = list(holding(p, other.joints)), 1
    announce.publish(ActuationScheme(mask=other.mask, sequence=1))
    suite.wait_for(lambda: applied and applied[-1].mask == other.mask, 60, f"{other.mask} applied")
    count = len(answerer.states)
    suite.wait_for(lambda: len(answerer.states) > count + 20, 60, "20 steps more")
    q = np.array([s.position for s in answerer.states])
    # held at rest: each torque reached its joint. Open loop, the rest is an unstable equilibrium
    # on MuJoCo's soft weld (its drift grows: 2e-4 rad at 0.6 s, 1.4e-1 at 1.5 s), so it is held
    # to its bound over the first 0.3 s there; the exact plant holds it over the whole run
    held = q if engine == "exact" else q[:30]
    assert np.abs(held - p.q_initial).max() < drift
    residual = np.linalg.norm(PairClosure(p).error(q[-1]))
    assert residual < (1e-9 if engine == "exact" else 1e-2), residual
    log = suite.log("sim_driver")
    assert "step failed" not in log and f"sim_driver: {name}, {engine} engine" in log


def test_a_command_naming_other_joints_is_refused_in_one_line(suite):
    p = closed_initial(pair("so101_pair"))
    nao = [f"nao_{j}" for j in range(p.n)]
    answerer = Answerer(suite, nao, np.zeros(p.n))
    suite.start(
        "nao_coop_dynamics",
        "sim_driver",
        "robot:=so101_pair",
        "mode:=lockstep",
        "start_subscribers:=1",
        params_file=False,
    )
    suite.wait_for(lambda: "command dropped" in suite.log("sim_driver"), 60, "the dropped command's line")
    log = suite.log("sim_driver")
    assert "nao_0" in log and "Traceback" not in log
    assert answerer.states and list(answerer.states[0].name) == list(p.joint_names)


@pytest.mark.parametrize(
    ("value", "words"),
    [("no_such_robot", "no such robot description"), ("/nonexistent/robot.yaml", "no such robot description")],
)
def test_a_robot_that_cannot_be_loaded_is_one_line_and_exit_2(suite, value, words):
    process = suite.start("nao_coop_dynamics", "sim_driver", f"robot:={value}", label="bad", params_file=False)
    assert process.wait(60) == 2
    log = suite.log("bad")
    assert words in log and "Traceback" not in log and "parameter robot:" in log
    suite.stopped.add("bad")


def test_nao_only_parameters_are_refused_for_a_described_robot(suite):
    process = suite.start(
        "nao_coop_dynamics", "sim_driver", "robot:=so101_pair", "object_mass:=0.5", label="bad", params_file=False
    )
    assert process.wait(60) == 2
    log = suite.log("bad")
    assert "parameter object_mass: NAO's; so101_pair takes it from its description" in log and "Traceback" not in log
    suite.stopped.add("bad")


def test_a_table_2_number_is_refused_for_a_described_robot(suite):
    """A NAO scheme number, given to another robot: one line, exit 2."""
    process = suite.start(
        "nao_coop_dynamics", "sim_driver", "robot:=so101_pair", "initial_scheme:='4'", label="bad", params_file=False
    )
    assert process.wait(60) == 2
    log = suite.log("bad")
    assert "Table 2's numbers are NAO's; so101_pair takes a mask of 5+5 digits or joint names" in log
    assert "Traceback" not in log
