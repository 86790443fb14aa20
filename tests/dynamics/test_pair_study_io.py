"""study/pair_study_io.py: both figures are drawn for 3003 schemes (Baxter's) and for a study
where no scheme was ever ok, and the bands figure shows the best 30 only."""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np

from nao_coop_dynamics.study import pair_study_io


def summaries(count: int, ok: bool = True) -> list[dict]:
    rng = np.random.default_rng(0)
    medians = np.sort(rng.lognormal(8.0, 1.0, count)) if ok else np.full(count, math.nan)
    return [
        {
            "scheme": f"{i:07b}-{i:07b}",
            "trajectories": 300,
            "ok": 290 if ok else 0,
            "median_eta": float(m),
            "above_peak_torque": 3,
            "bands": [0, 10, 80, 150, 50] if ok else [0] * 5,
            "actuated": "a b c d e f g h",
        }
        for i, m in enumerate(medians)
    ]


def test_the_figures_are_drawn_for_thousands_of_schemes(tmp_path, monkeypatch):
    drawn = []
    real = plt.Axes.barh
    monkeypatch.setattr(plt.Axes, "barh", lambda self, y, *a, **k: drawn.append(len(y)) or real(self, y, *a, **k))
    schemes = summaries(3003)
    pair_study_io.figure_distribution(schemes, tmp_path / "d.png", "t", "N^2 m^2 s")
    pair_study_io.figure_best(schemes, (10.0, 1e3, 1e4, 1e5), tmp_path / "b.png", "t")
    assert (tmp_path / "d.png").stat().st_size > 10_000 and (tmp_path / "b.png").stat().st_size > 10_000
    assert set(drawn) == {pair_study_io.BEST}  # every band's bars: the best 30 only


def test_a_study_with_no_scheme_ever_ok_still_draws(tmp_path):
    schemes = summaries(5, ok=False)
    pair_study_io.figure_distribution(schemes, tmp_path / "d.png", "t", "J")
    pair_study_io.figure_best(schemes, (1.0, 10.0, 100.0, 1000.0), tmp_path / "b.png", "t")
    assert (tmp_path / "d.png").is_file() and (tmp_path / "b.png").is_file()
