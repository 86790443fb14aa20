"""``nao-coop render`` (cli/render.py): a bag's animation written as GIF (MP4 through
imageio-ffmpeg); its options checked before the bag is read; every bad input one line, exit 2."""

from __future__ import annotations

import argparse
import pathlib

import numpy as np
import pytest
from rclpy.qos import QoSProfile
from rclpy.serialization import serialize_message
from rosgraph_msgs.msg import Clock

from nao_coop_dynamics.bags.format import qos_records
from nao_coop_dynamics.bags.scene import type_hash
from nao_coop_dynamics.bags.writer import BagWriter
from nao_coop_dynamics.cli import render as render_command
from nao_coop_dynamics.cli.main import main
from nao_coop_kinematics.cli.support import UsageError

SAMPLE = pathlib.Path(__file__).resolve().parents[2] / "bags" / "sample_lockstep"


def args(tmp_path, **values):
    defaults = {"bag": str(SAMPLE), "out": str(tmp_path / "arms.gif"), "fps": 15.0, "speed": 1.0, "params_file": None}
    defaults["robot"] = None
    return argparse.Namespace(**{**defaults, **values})


def test_bad_output_is_a_usage_error(tmp_path):
    with pytest.raises(UsageError, match="gif or .mp4"):
        render_command.run(args(tmp_path, out=str(tmp_path / "arms.avi")))
    for fps in (0.0, 61.0, float("nan")):
        with pytest.raises(UsageError, match=r"--fps must be in \(0, 60\]"):
            render_command.run(args(tmp_path, fps=fps))
    for speed in (0.0, -2.0, float("nan")):
        with pytest.raises(UsageError, match="--speed must be positive"):
            render_command.run(args(tmp_path, speed=speed))
    assert not (tmp_path / "arms.gif").exists()


def test_save_takes_the_writer_from_the_suffix_and_names_what_it_cannot_write(tmp_path):
    class Animation:  # what save hands the writer to
        def save(self, path, writer, dpi, progress_callback=None):
            self.saved = (path, type(writer).__name__, dpi)
            for i in range(3):
                if progress_callback is not None:
                    progress_callback(i, 3)
            pathlib.Path(path).write_bytes(b"")

    anim = Animation()
    render_command.save(anim, tmp_path / "a.GIF", 10.0)
    assert anim.saved == (str(tmp_path / "a.GIF"), "PillowWriter", 90)
    with pytest.raises(UsageError, match="the suffix must be .gif or .mp4"):
        render_command.save(anim, tmp_path / "a.webm", 10.0)

    class Unwritable:
        def save(self, path, writer, dpi, progress_callback=None):
            raise PermissionError(13, "Permission denied")

    with pytest.raises(UsageError, match=r"^cannot write .*a.gif: Permission denied$"):
        render_command.save(Unwritable(), tmp_path / "a.gif", 10.0)


def test_a_progress_bar_counts_the_frames_on_stderr(tmp_path, capsys):
    class Animation:
        def save(self, path, writer, dpi, progress_callback=None):
            for i in range(4):
                progress_callback(i, 4)

    render_command.save(Animation(), tmp_path / "a.gif", 10.0, frames=4, progress=True)
    err = capsys.readouterr().err
    assert err.startswith("\rrender:") and "/4 [" in err  # a bar over the 4 frames, cleared at the end


def test_render_is_a_command(tmp_path, capsys):
    assert main(["render", str(SAMPLE), "--out", str(tmp_path / "arms.avi")]) == 2
    assert ".gif or .mp4" in capsys.readouterr().err
    assert main(["render", str(tmp_path / "absent"), "--out", str(tmp_path / "arms.gif")]) == 2
    err = capsys.readouterr().err
    assert "absent" in err and err.count("\n") == 1


def test_a_bag_without_joint_states_is_one_line_naming_it(tmp_path, capsys):
    bag = BagWriter(tmp_path / "clock_only")
    bag.add_topic(
        "/clock", "rosgraph_msgs/msg/Clock", qos_records([QoSProfile(depth=1)]), type_hash("rosgraph_msgs/msg/Clock")
    )
    bag.write("/clock", 1, serialize_message(Clock()))
    bag.close()
    assert main(["render", str(tmp_path / "clock_only"), "--out", str(tmp_path / "arms.gif")]) == 2
    err = capsys.readouterr().err
    assert "clock_only" in err and "no joint_states" in err and err.count("\n") == 1
    assert not (tmp_path / "arms.gif").exists()


def test_a_short_gif_of_the_sample(tmp_path, capsys):
    from PIL import Image

    out = tmp_path / "arms.gif"
    assert main(["render", str(SAMPLE), "--out", str(out), "--fps", "1", "--speed", "10"]) == 0
    (line,) = capsys.readouterr().out.splitlines()
    with Image.open(out) as image:
        frames = image.n_frames
    assert (
        line.startswith(f"wrote {out}: {frames} frames, ") and "s of run at 10x" in line and "scheme segments" in line
    )


def described_bag(directory: pathlib.Path, name: str) -> tuple[list[str], list[str]]:
    """A short run of a described robot as its nodes record it: joint_states naming its URDF's
    joints along its demo motion, and a switch at 0.5 s. Returns the two masks and the names."""
    from sensor_msgs.msg import JointState

    from nao_coop_kinematics.planning.pair_demo_path import demo_path
    from nao_coop_kinematics.ros.scheme_msgs import scheme_message
    from nao_coop_kinematics.ros.stamps import to_stamp
    from nao_coop_kinematics.runtime.suite_robot import holding_schemes, load_described_robot
    from nao_coop_msgs.msg import ActuationScheme

    robot = load_described_robot(name)
    (first, _), (second, _) = holding_schemes(robot)[:2]
    path = demo_path(robot.pair, first, 1.0, 0.1, 20.0)
    bag = BagWriter(directory)
    for topic, type_name in (("/joint_states", "sensor_msgs/msg/JointState"),
                             ("/actuation_scheme", "nao_coop_msgs/msg/ActuationScheme")):  # fmt: skip
        bag.add_topic(topic, type_name, qos_records([QoSProfile(depth=1)]), type_hash(type_name))
    masks = []
    for sequence, (joints, at) in enumerate(((first, 0.0), (second, 0.5))):
        msg = scheme_message(robot.joint_names, None, robot.joint_set(joints), sequence, to_stamp(at))
        bag.write("/actuation_scheme", int(at * 1e9) + 1, serialize_message(msg))
        masks.append(msg.mask)
    assert isinstance(msg, ActuationScheme)
    for k, t in enumerate(path.t):
        state = JointState(name=list(robot.joint_names), position=path.q[k].tolist(), velocity=path.qd[k].tolist())
        state.header.stamp = to_stamp(float(t))
        bag.write("/joint_states", int(t * 1e9) + 2, serialize_message(state))
    bag.close()
    return masks, list(robot.joint_names)


def test_a_described_robots_run_is_rendered_with_its_own_joints_and_scheme(tmp_path, capsys):
    """``render --robot so101_pair``: the bag's joint_states name the URDF's joints; the frames draw
    the pair (viz/pair_draw.py) and name its scheme."""
    from PIL import Image

    from nao_coop_dynamics.bags.reader import read_messages
    from nao_coop_dynamics.bags.series import run_series
    from nao_coop_dynamics.report.render import inputs_at
    from nao_coop_dynamics.report.render_arms import PairArms
    from nao_coop_kinematics.runtime.suite_robot import load_described_robot

    masks, names = described_bag(tmp_path / "so101", "so101_pair")
    out = tmp_path / "so101.gif"
    assert main(["--robot", "so101_pair", "render", str(tmp_path / "so101"), "--out", str(out), "--fps", "4"]) == 0
    assert "2 scheme segments" in capsys.readouterr().out
    with Image.open(out) as image:
        assert image.n_frames >= 4
    arms = PairArms(load_described_robot("so101_pair"))
    series = run_series(list(read_messages(tmp_path / "so101")), names)
    assert [s.mask for s in series.segments] == masks
    late = inputs_at(series, arms, 0.9, 0.01)
    k = int(np.searchsorted(series.t, 0.9, side="right")) - 1
    assert late.scheme.mask == masks[1] and np.allclose(late.q, series.q[k])
    lower, upper = arms.extent(late)
    assert (upper - lower).max() > 0.1  # the two arms and the object, not a point
    # NAO's render of the same bag: its joints are not NAO's, one line
    assert main(["render", str(tmp_path / "so101"), "--out", str(tmp_path / "nao.gif")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert main(["--robot", "so101_pair", "render", str(tmp_path / "so101"), "--out", str(out),
                 "--params-file", "config/suite.yaml"]) == 2  # fmt: skip
    assert "its object is its description's" in capsys.readouterr().err
