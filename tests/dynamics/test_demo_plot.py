"""The demo's plot (report/demo_plot.py), drawn from the committed sample bag: a panel per actuated joint,
the error and eta; the legend names every segment and stays off the data."""

from __future__ import annotations

import pathlib

import matplotlib.pyplot as plt
import pytest

from nao_coop_dynamics.bags.reader import read_messages
from nao_coop_dynamics.bags.series import run_series
from nao_coop_dynamics.report.demo_plot import figure

SAMPLE = pathlib.Path(__file__).resolve().parents[2] / "bags" / "sample_lockstep"


@pytest.fixture(scope="module")
def series(config):
    return run_series(list(read_messages(SAMPLE)), config.joint_names)


def test_demo_plot_keeps_the_legend_off_the_data(series):
    fig = figure(series)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    (legend,) = fig.legends
    box = legend.get_window_extent(renderer)
    panels = fig.axes
    assert len(panels) == len(series.actuated_ever()) + 2
    for ax in panels:
        assert not box.overlaps(ax.get_window_extent(renderer))
    labels = [text.get_text() for text in legend.get_texts()]
    assert all(any(s.mask in label for label in labels) for s in series.segments)
    assert {"measured", "reference"} <= set(labels)
    plt.close(fig)


def test_the_title_is_the_caller_s(series):
    titled, default = figure(series, title="run 7"), figure(series)
    assert titled.get_suptitle() == "run 7" and default.get_suptitle().startswith("nao-coop demo")
    plt.close(titled)
    plt.close(default)
