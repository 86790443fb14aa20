"""The scheme manager on a described robot (``robot:=NAME``): list_schemes answers every C(N, m)
scheme of the pair's census; a request it cannot take (inadmissible, a Table 2 number, more
motors than m) is refused in one line; with the driver in lock-step and the controller holding
the arms at rest, a switch to another admissible scheme is checked, applied by the driver and
announced under the robot's joint names; what a described robot cannot start with is refused."""

from __future__ import annotations

import math

import numpy as np
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from nao_coop_kinematics.ros.stamps import to_stamp
from nao_coop_kinematics.runtime.suite_robot import default_scheme, holding_schemes, load_described_robot
from nao_coop_msgs.msg import ActuationScheme, ClosedChainState, ControllerStatus
from nao_coop_msgs.srv import ListSchemes, SetScheme

LATCHED_IN = QoSProfile(depth=50, durability=DurabilityPolicy.TRANSIENT_LOCAL)
ROBOT = load_described_robot("so101_pair")
SCHEMES = math.comb(ROBOT.n, ROBOT.m)  # so101_pair: N = 10, m = 4: 210


def test_list_schemes_and_the_requests_refused_in_one_line(suite):
    announced = suite.record(ActuationScheme, "actuation_scheme", LATCHED_IN)
    suite.start("nao_coop_dynamics", "scheme_manager", "robot:=so101_pair", params_file=False)
    listing = suite.probe.create_client(ListSchemes, "scheme_manager/list_schemes")
    every = suite.call(listing, ListSchemes.Request(distinct=False), timeout=60)
    assert len(every.schemes) == SCHEMES
    inadmissible = [s for s in every.schemes if not s.admissible]
    assert [s.mask for s in inadmissible] == ["10001-10001"]
    assert inadmissible[0].reason == "free translation along [0.0, 0.0, 1.0]"
    assert all(s.paper_number == 0 for s in every.schemes)
    # two SO-101s are each other's image: each scheme's image is the other arm's same joints
    assert all(s.mirror_mask == "-".join(s.mask.split("-")[::-1]) for s in every.schemes)
    distinct = suite.call(listing, ListSchemes.Request(distinct=True, admissible_only=True))
    assert len(distinct.schemes) == 110 - 1  # one per image pair, the inadmissible one left out

    suite.wait_for(lambda: announced, 30, "the initial scheme on actuation_scheme")
    start = ROBOT.parse(default_scheme(ROBOT))
    assert announced[-1].mask == start.mask and announced[-1].paper_number == 0
    assert list(announced[-1].actuated_joint_names) == [ROBOT.joint_names[j] for j in start.joints]

    client = suite.probe.create_client(SetScheme, "scheme_manager/set_scheme")
    for scheme, words in (
        ("10001-10001", "10001-10001 is inadmissible: free translation along [0.0, 0.0, 1.0]"),
        ("41", "Table 2's numbers are NAO's; so101_pair takes a mask of 5+5 digits or joint names"),
        ("11100-11000", "actuates 5 joints: so101_pair takes 4 motors exactly so far"),
    ):
        answer = suite.call(client, SetScheme.Request(scheme=scheme, activate_asap=True))
        assert not answer.ok and answer.message.startswith("refused: ") and words in answer.message, answer.message
        assert "\n" not in answer.message and answer.active.mask == start.mask
    # what it cannot start with, set later: refused in the same words
    parameters = suite.probe.create_client(SetParameters, "scheme_manager/set_parameters")
    on = Parameter(name="thermal_rotation", value=ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=True))
    result = suite.call(parameters, SetParameters.Request(parameters=[on])).results[0]
    assert not result.successful and result.reason == "thermal_rotation: so101_pair has no heat model yet"
    assert "Traceback" not in suite.log("scheme_manager")


def test_a_switch_at_rest_is_applied_by_the_driver(suite):
    p, start = ROBOT.pair, ROBOT.parse(default_scheme(ROBOT))
    other = ROBOT.joint_set(holding_schemes(ROBOT)[1][0])  # the next easiest to hold
    applied = suite.record(ActuationScheme, "sim_driver/applied_scheme", LATCHED_IN)
    status = suite.record(ControllerStatus, "controller/status", 5000)
    # the arms held at rest where the driver starts them, for longer than the test runs
    # (the controller interpolates between the samples: each 1 s apart)
    times = np.arange(0.0, 600.0 + 0.5, 1.0)
    deep = QoSProfile(
        depth=len(times), durability=DurabilityPolicy.TRANSIENT_LOCAL, reliability=ReliabilityPolicy.RELIABLE
    )
    reference = suite.probe.create_publisher(ClosedChainState, "reference", deep)
    common = ("robot:=so101_pair", "use_sim_time:=true")
    suite.start("nao_coop_dynamics", "controller", *common, params_file=False)
    # the switch's wait for the driver is steady time: a lock-step run on a loaded machine may take
    # more than the default 2 s to apply it (as tests/ros/harness.py's automatic_switch says)
    suite.start("nao_coop_dynamics", "scheme_manager", *common, "default_timeout:=10.0", params_file=False)
    suite.wait_for(
        lambda: suite.probe.count_subscribers("reference") >= 2, 60, "the controller's and manager's reference"
    )
    zero, actuated = [0.0] * p.n, [j in start.joints for j in range(p.n)]
    for t in times:
        reference.publish(
            ClosedChainState(
                stamp=to_stamp(float(t)), name=list(p.joint_names), position=p.q_initial.tolist(),
                velocity=zero, acceleration=zero, actuated=actuated,
            )
        )  # fmt: skip
    suite.start(
        "nao_coop_dynamics", "sim_driver", *common[:1], "mode:=lockstep", "start_subscribers:=2", params_file=False
    )
    suite.wait_for(lambda: len([s for s in status if not s.stale_input]) > 50, 120, "the arms under control")

    client = suite.probe.create_client(SetScheme, "scheme_manager/set_scheme")
    answer = suite.call_when_ready(client, SetScheme.Request(scheme=other.mask, activate_asap=True), timeout=60)
    assert answer.ok and answer.message.startswith(f"switched to {other.mask} (4 motors)"), answer.message
    assert answer.active.mask == other.mask and answer.active.sequence == 1 and answer.active.paper_number == 0
    assert list(answer.active.actuated_joint_names) == [ROBOT.joint_names[j] for j in other.joints]
    suite.wait_for(lambda: applied and applied[-1].mask == other.mask, 30, f"{other.mask} applied by the driver")
    assert applied[-1].sequence == 1
    suite.wait_for(lambda: f"scheme {other.mask} adopted (sequence 1)" in suite.log("controller"), 30, "adopted")
    assert "4 motors exactly, no heat model yet" in suite.log("scheme_manager")


@pytest.mark.parametrize(
    "setting, words",
    [
        ("object_mass:=0.5", "parameter object_mass: NAO's; so101_pair takes it from its description"),
        ("thermal_rotation:=true", "parameter thermal_rotation: so101_pair has no heat model yet"),
        ("max_motors:=5", "parameter max_motors: so101_pair takes 4 motors exactly so far"),
        ("initial_scheme:=10001-10001", "initial_scheme: 10001-10001 is inadmissible"),
    ],
)
def test_what_a_described_robot_cannot_start_with_is_refused_in_one_line(suite, setting, words):
    process = suite.start("nao_coop_dynamics", "scheme_manager", "robot:=so101_pair", setting, params_file=False)
    assert process.wait(60) == 2
    log = suite.log("scheme_manager")
    assert words in log and "Traceback" not in log, log
