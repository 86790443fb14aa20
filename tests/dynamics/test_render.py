"""The animation of a bag: the scene's inputs at each frame, and a short GIF written and read back."""

from __future__ import annotations

import argparse
import pathlib

import numpy as np
import pytest

from nao_coop_dynamics.bags.reader import read_messages
from nao_coop_dynamics.bags.series import run_series
from nao_coop_dynamics.report.render import animation, frame_times, inputs_at
from nao_coop_kinematics.runtime.params_file import load_suite_object
from nao_coop_kinematics.viz.scene import Scene

SAMPLE = pathlib.Path(__file__).resolve().parents[2] / "bags" / "sample_lockstep"


@pytest.fixture(scope="module")
def series(config):
    return run_series(list(read_messages(SAMPLE)), config.joint_names)


def test_inputs_follow_the_run(series, config):
    for segment in series.segments:
        t = 0.5 * (segment.start + segment.end)
        inputs = inputs_at(series, config, t, 0.01)
        assert inputs.scheme.mask == segment.mask and inputs.paper_number == segment.paper_number
        k = int(np.searchsorted(series.t, t, side="right")) - 1
        assert np.allclose(config.to_nao(inputs.q), series.q[k])
    times = frame_times(series, fps=10.0, speed=2.0)
    assert times[0] == 0.0 and times[-1] == pytest.approx(series.t[-1])
    assert np.allclose(np.diff(times[:-1]), 0.2)


def test_a_short_gif_is_written(series, config, model, tmp_path):
    from PIL import Image

    from nao_coop_dynamics.cli import render as render_command

    box = load_suite_object().box(config, model)
    _, anim, frames = animation(series, config, Scene(config, model, box), fps=5.0, speed=2.0)
    out = tmp_path / "arms.gif"
    render_command.save(anim, out, 5.0)
    with Image.open(out) as image:
        assert image.n_frames == frames == len(frame_times(series, 5.0, 2.0))


def test_bad_output_is_a_usage_error(tmp_path):
    from nao_coop_dynamics.cli import render as render_command
    from nao_coop_kinematics.cli.support import UsageError

    args = argparse.Namespace(bag=str(SAMPLE), out=str(tmp_path / "arms.avi"), fps=15.0, speed=1.0, params_file=None)
    with pytest.raises(UsageError, match="gif or .mp4"):
        render_command.run(args)
    args.out, args.fps = str(tmp_path / "arms.gif"), 0.0
    with pytest.raises(UsageError, match="fps"):
        render_command.run(args)


def test_render_is_a_command(tmp_path, capsys):
    from nao_coop_dynamics.cli.main import main

    assert main(["render", str(SAMPLE), "--out", str(tmp_path / "arms.avi")]) == 2
    assert ".gif or .mp4" in capsys.readouterr().err
    assert main(["render", str(tmp_path / "absent"), "--out", str(tmp_path / "arms.gif")]) == 2
