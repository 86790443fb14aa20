"""report/render_arms.py: a frame's arms for every robot. A pair's extent holds both arms, the
grasp, the object's span and the base; its views draw the span and colour the scheme's joints;
NAO's arms take the messages' angles to the model's and back."""

from __future__ import annotations

import functools

import matplotlib.pyplot as plt
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from matplotlib.patches import Polygon

from nao_coop_dynamics.report.render_arms import NaoArms, PairArms
from nao_coop_kinematics.runtime.suite_robot import default_scheme, load_described_robot
from nao_coop_kinematics.viz import pair_draw
from nao_coop_kinematics.viz.draw import VIEWS
from nao_coop_kinematics.viz.scene import ACTUATED, SceneInputs


@functools.cache
def arms(name: str) -> PairArms:
    return PairArms(load_described_robot(name))


def inputs(a: PairArms, q: np.ndarray, mask: str | None) -> SceneInputs:
    return SceneInputs(q=q, scheme=None if mask is None else a.parse(mask))


@settings(max_examples=15, deadline=None)
@given(name=st.sampled_from(["so101_pair", "baxter"]), seed=st.integers(0, 10**6))
def test_a_pairs_extent_holds_everything_the_frame_draws(name, seed):
    a = arms(name)
    q = a.pair.q_initial + 0.2 * np.random.default_rng(seed).normal(size=a.pair.n)  # drawn as measured
    lower, upper = a.extent(inputs(a, q, None))
    points = pair_draw.pair_points(a.pair, q)
    span = pair_draw.object_span(a.pair, points)
    drawn = np.vstack([*points.arms, points.grasp[None], np.zeros((1, 3))] + ([span.corners()] if span else []))
    assert np.all(drawn >= lower - 1e-12) and np.all(drawn <= upper + 1e-12)


def test_a_pairs_views_draw_the_span_and_colour_the_schemes_joints():
    a = arms("so101_pair")
    mask = default_scheme(a.robot)
    fig, ax = plt.subplots()
    try:
        a.draw(ax, inputs(a, a.pair.q_initial, mask), VIEWS["front"])
        assert any(isinstance(p, Polygon) for p in ax.patches)  # the object from hand to hand
        actuated = [line for line in ax.lines if line.get_marker() == "o" and line.get_markerfacecolor() == ACTUATED]
        assert len(actuated) == len(a.parse(mask).actuated)
    finally:
        plt.close(fig)
    assert a.spans and len(a.legend()) == len(pair_draw.legend_handles(True))
    assert a.from_message(np.arange(a.pair.n) * 0.1).tolist() == (np.arange(a.pair.n) * 0.1).tolist()


def test_naos_arms_take_the_messages_angles(config):
    a = NaoArms(config, None)
    q_nao = np.linspace(-0.5, 0.5, 10)
    np.testing.assert_allclose(config.to_nao(a.from_message(q_nao)), q_nao)
    assert a.parse("11100-00100").mask == "11100-00100" and list(a.joint_names) == list(config.joint_names)
