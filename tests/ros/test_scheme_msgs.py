"""ros/scheme_msgs.py: the ActuationScheme of a minimal scheme carries its Table 2 number, of a
redundant set 0; the actuated joints by name, in joint order; the sequence and stamp given."""

from __future__ import annotations

from builtin_interfaces.msg import Time
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.actuation import parse_actuated, table_number
from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.ros.scheme_msgs import scheme_message
from nao_coop_kinematics.schemes import SchemeTable, all_schemes

TABLE = SchemeTable(load_table2())


@settings(max_examples=40, deadline=None)
@given(scheme=st.sampled_from(all_schemes()), sequence=st.integers(0, 2**31 - 1))
def test_a_scheme_is_announced_by_name_and_number(config, scheme, sequence):
    msg = scheme_message(config.joint_names, TABLE, scheme, sequence, Time(sec=3, nanosec=5))
    assert msg.mask == scheme.mask and msg.sequence == sequence
    assert msg.actuated_joint_names == [config.joint_names[j] for j in scheme.actuated]
    assert msg.paper_number == TABLE.number(scheme) > 0
    assert (msg.stamp.sec, msg.stamp.nanosec) == (3, 5)


def test_a_redundant_set_has_no_table_number_and_no_stamp_unless_given(config):
    joint_set = parse_actuated("10101-10001")
    msg = scheme_message(config.joint_names, TABLE, joint_set)
    assert msg.paper_number == table_number(TABLE, joint_set) == 0
    assert len(msg.actuated_joint_names) == 5 and msg.sequence == 0
    assert (msg.stamp.sec, msg.stamp.nanosec) == (0, 0)


def test_a_described_robots_set_is_announced_by_its_joint_names_with_no_table_number():
    from nao_coop_kinematics.runtime.suite_robot import load_described_robot

    robot = load_described_robot("baxter")
    joint_set = robot.parse("1110110-0101010")
    msg = scheme_message(robot.joint_names, None, joint_set, 3)
    assert msg.mask == "1110110-0101010" and msg.paper_number == robot.paper_number(joint_set) == 0
    assert msg.actuated_joint_names == ["right_s0", "right_s1", "right_e0", "right_w0", "right_w1"] + [
        "left_s1",
        "left_e1",
        "left_w1",
    ]
    assert msg.sequence == 3
