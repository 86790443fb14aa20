"""``nao-coop render`` (cli/render.py): a bag's animation written as GIF (MP4 through
imageio-ffmpeg); its options checked before the bag is read; every bad input one line, exit 2."""

from __future__ import annotations

import argparse
import pathlib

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
