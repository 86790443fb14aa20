"""Bags: the committed sample verifies and recomputes; bad bags get clear errors; the
recorder writes complete bags on SIGINT; replay plays a bag's messages."""

from __future__ import annotations

import pathlib
import shutil
import signal
import time

import pytest
from mcap.writer import Writer
from rclpy.duration import Duration
from sensor_msgs.msg import JointState

from nao_coop_dynamics.bags.reader import BagFormatError, verify
from nao_coop_dynamics.cli.main import main
from nao_coop_msgs.msg import EffortCommand

from .harness import REPO, Suite

SAMPLE = REPO / "bags" / "sample_lockstep"


def test_the_committed_bag_verifies(capsys):
    contents = verify(SAMPLE)
    assert contents.counts["/joint_states"] > 100
    assert contents.types["/controller/commands"] == "nao_coop_msgs/msg/EffortCommand"
    assert set(contents.counts) >= {
        "/joint_states",
        "/reference",
        "/controller/commands",
        "/actuation_scheme",
        "/sim_driver/applied_scheme",
        "/clock",
    }
    assert main(["bag", "verify", str(SAMPLE)]) == 0


def test_recompute_of_the_committed_bag_matches_its_torques(capsys):
    assert main(["bag", "recompute", str(SAMPLE)]) == 0
    out, _ = capsys.readouterr()
    assert "largest difference 0.000e+00" in out or "e-1" in out


def copy_sample(tmp_path) -> pathlib.Path:
    target = tmp_path / "bag"
    shutil.copytree(SAMPLE, target)
    return target


def test_bad_bags_get_clear_errors(tmp_path):
    (tmp_path / "empty").mkdir()
    with pytest.raises(BagFormatError, match="no .mcap file"):
        verify(tmp_path / "empty")
    with pytest.raises(BagFormatError, match="no such directory"):
        verify(tmp_path / "absent")
    truncated = copy_sample(tmp_path)
    mcap = next(truncated.glob("*.mcap"))
    data = mcap.read_bytes()
    mcap.write_bytes(data[: len(data) // 2])
    with pytest.raises(BagFormatError, match="truncated|disagree|messages"):
        verify(truncated)
    not_a_bag = tmp_path / "text"
    not_a_bag.mkdir()
    (not_a_bag / "x.mcap").write_text("hello, not an mcap file")
    (not_a_bag / "metadata.yaml").write_text((SAMPLE / "metadata.yaml").read_text())
    with pytest.raises(BagFormatError, match="unreadable or truncated"):
        verify(not_a_bag)
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    with open(foreign / "foreign_0.mcap", "wb") as stream:
        writer = Writer(stream)
        writer.start(profile="ros2", library="test")
        schema = writer.register_schema(name="x", encoding="jsonschema", data=b"{}")
        channel = writer.register_channel(topic="/x", message_encoding="json", schema_id=schema)
        writer.add_message(channel, log_time=1, data=b"{}", publish_time=1)
        writer.finish()
    (foreign / "metadata.yaml").write_text("rosbag2_bagfile_information: {topics_with_message_count: []}\n")
    with pytest.raises(BagFormatError, match="foreign schema"):
        verify(foreign)
    no_metadata = copy_sample(tmp_path / "m")
    (no_metadata / "metadata.yaml").unlink()
    with pytest.raises(BagFormatError, match="bag repair"):
        verify(no_metadata)


def test_cli_bag_errors_are_one_line_exit_2(tmp_path, capsys):
    assert main(["bag", "verify", str(tmp_path)]) == 2
    _, err = capsys.readouterr()
    assert "no .mcap file" in err and len(err.strip().splitlines()) == 1


def test_recorder_writes_a_complete_bag_on_sigint(tmp_path):
    suite = Suite(tmp_path)
    try:
        bag = tmp_path / "run"
        suite.start("nao_coop_dynamics", "recorder", f"output:={bag}", params_file=False)
        joints = []
        suite.probe.create_subscription(JointState, "joint_states", joints.append, 100)
        suite.wait_for_nodes("recorder")
        suite.lockstep("kinematics", "controller", "scheme_manager", driver_args=("start_subscribers:=5",))
        steps_seen = lambda: {(m.header.stamp.sec, m.header.stamp.nanosec) for m in joints}  # noqa: E731
        suite.wait_for(lambda: len(steps_seen()) > 150, 120, "150 steps")
        for label in ("sim_driver", "kinematics", "controller", "scheme_manager"):
            suite.stop(label)
        assert suite.stop("recorder") == 0
    finally:
        suite.close()
    contents = verify(bag)
    assert (bag / "metadata.yaml").is_file()
    assert contents.counts["/joint_states"] >= 150
    # every step and its command are there: the recorder was connected before the first step
    from nao_coop_dynamics.bags.analysis import seconds
    from nao_coop_dynamics.bags.reader import read_messages

    steps, answered, in_log_order = set(), set(), []
    for topic, _, msg in read_messages(bag, {"/joint_states", "/controller/commands"}):
        if topic == "/joint_states":
            steps.add(round(seconds(msg.header.stamp), 6))
            in_log_order.append(seconds(msg.header.stamp))
        else:
            answered.add(round(seconds(msg.joint_states_stamp), 6))
    assert min(steps) == 0.0  # the driver's first step waited for the recorder
    # taken in batches, nothing is lost, the last batch at the stop included, and each message's
    # log time is when it arrived: the steps in log-time order are in time order
    assert {round(seconds(m.header.stamp), 6) for m in joints} <= steps
    assert in_log_order == sorted(in_log_order)
    # the commands of those steps are there too once the recorder has discovered the
    # controller (DDS discovery between two new participants can take a few seconds)
    if answered:
        assert len({s for s in steps if s >= min(answered)} - answered) <= 2


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["sigint", "sigterm"])
def test_the_last_batch_is_taken_at_the_stop(tmp_path, sig):
    """With batches of 0.1 s (the longest), the messages of the last batch (and a topic whose
    first message is in it) are in the bag when the recorder is stopped right after they were
    published."""
    suite = Suite(tmp_path)
    try:
        bag = tmp_path / "run"
        suite.start("nao_coop_dynamics", "recorder", f"output:={bag}", "batch_period:=0.1", params_file=False)
        publisher = suite.probe.create_publisher(JointState, "joint_states", 100)
        commands = suite.probe.create_publisher(EffortCommand, "controller/commands", 100)
        suite.wait_for(lambda: publisher.get_subscription_count() >= 1, 30, "the recorder's subscription")
        suite.wait_for(lambda: commands.get_subscription_count() >= 1, 30, "the recorder's subscription")
        for k in range(60):
            msg = JointState(name=["a"], position=[float(k)])
            msg.header.stamp.sec = k
            publisher.publish(msg)
            time.sleep(0.002)  # kept: a driver's 500 Hz pace, the recorder's load under test
        commands.publish(EffortCommand(name=["a"], effort=[1.0]))  # its topic's first message
        # reliable writers matched to the recorder's readers: every message acknowledged, i.e. in
        # the recorder's queues, so the batch taken at the stop is the one that holds them
        for writer in (publisher, commands):
            assert writer.wait_for_all_acked(Duration(seconds=30)), "the recorder did not acknowledge"
        assert suite.stop("recorder", sig) == 0
    finally:
        suite.close()
    contents = verify(bag)
    assert contents.counts["/joint_states"] == 60 and contents.counts["/controller/commands"] == 1


def test_unwritable_bag_path_is_a_clear_error(tmp_path):
    suite = Suite(tmp_path)
    try:
        process = suite.start("nao_coop_dynamics", "recorder", "output:=/proc/nao_coop_bag", params_file=False)
        assert process.wait(timeout=60) == 2
        assert "cannot write the bag" in suite.log("recorder")
    finally:
        suite.close()


def test_replay_plays_the_bag(tmp_path):
    suite = Suite(tmp_path)
    try:
        commands = []
        suite.probe.create_subscription(EffortCommand, "controller/commands", commands.append, 1000)
        expected = verify(SAMPLE).counts["/controller/commands"]
        process = suite.start(
            "nao_coop_dynamics",
            "replay",
            "rate:=5.0",
            "topics:=['/controller/commands']",
            "wait_for_subscribers:=1",
            params_file=False,
            extra=(str(SAMPLE),),
        )
        assert process.wait(timeout=120) == 0, suite.log("replay")
        suite.wait_for(lambda: len(commands) >= expected, 10, f"{expected} replayed commands")
        assert len(commands) == expected
    finally:
        suite.close()


def test_a_killed_recorder_loses_under_half_a_second_and_bag_repair_rebuilds_it(tmp_path):
    import signal
    import time

    suite = Suite(tmp_path)
    bag = tmp_path / "killed"
    try:
        suite.start("nao_coop_dynamics", "recorder", f"output:={bag}", params_file=False)
        suite.wait_for_nodes("recorder")
        suite.start(
            "nao_coop_dynamics",
            "replay",
            "rate:=1.0",
            "wait_for_subscribers:=1",
            "loop:=true",
            params_file=False,
            extra=(str(SAMPLE),),
        )
        mcap = bag / "killed_0.mcap"
        suite.wait_for(lambda: mcap.exists() and mcap.stat().st_size > 50_000, 60, "a recording under way")
        time.sleep(1.5)  # kept: the recording's run time before the kill is the behaviour under test
        killed_at = time.time_ns()
        suite.stop("recorder", signal.SIGKILL)
    finally:
        suite.close()
    with pytest.raises(BagFormatError, match="bag repair"):
        verify(bag)
    assert main(["bag", "repair", str(bag)]) == 0
    contents = verify(bag)  # rosbags and the mcap reader open it
    assert contents.messages > 100
    from nao_coop_dynamics.bags.reader import iter_raw

    last = max(log_time for _, _, log_time, _ in iter_raw(contents.mcap))
    assert (killed_at - last) * 1e-9 <= 0.5  # chunks flushed every 0.05 s, batches of 0.05 s, a loaded machine
