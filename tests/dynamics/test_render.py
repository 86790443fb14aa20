"""The animation of a bag: the scene's inputs at each frame, and a short GIF written and read back."""

from __future__ import annotations

import pathlib

import numpy as np
import pytest

from nao_coop_dynamics.bags.reader import read_messages
from nao_coop_dynamics.bags.series import run_series
from nao_coop_dynamics.report.render import animation, frame_times, inputs_at
from nao_coop_dynamics.report.render_arms import NaoArms
from nao_coop_kinematics.runtime.params_file import load_suite_object
from nao_coop_kinematics.viz.scene import Scene

SAMPLE = pathlib.Path(__file__).resolve().parents[2] / "bags" / "sample_lockstep"


@pytest.fixture(scope="module")
def series(config):
    return run_series(list(read_messages(SAMPLE)), config.joint_names)


def test_inputs_follow_the_run(series, config):
    for segment in series.segments:
        t = 0.5 * (segment.start + segment.end)
        inputs = inputs_at(series, NaoArms(config, None), t, 0.01)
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
    _, anim, frames = animation(series, NaoArms(config, Scene(config, model, box)), fps=5.0, speed=2.0)
    out = tmp_path / "arms.gif"
    render_command.save(anim, out, 5.0)
    with Image.open(out) as image:
        assert image.n_frames == frames == len(frame_times(series, 5.0, 2.0))
