"""The figures of a described robot's study (study/pair_study.py), readable for thousands of
schemes: the distribution of every scheme's median eta, and the best schemes' eta bands."""

from __future__ import annotations

import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from nao_coop_dynamics.study.study import band_labels  # noqa: E402

BEST = 30  # schemes on the bands figure
COLOURS = ["#1a9850", "#91cf60", "#d9ef8b", "#fee08b", "#fc8d59", "#d73027"]


def figure_distribution(schemes: list[dict], path: pathlib.Path, title: str, unit: str) -> None:
    """A histogram of every scheme's median eta (log bins), the best ``BEST`` marked.

    Args:
        schemes: pair_study.scheme_summary's entries, best first.
        path: the PNG to write.
        title: the figure's title.
        unit: eta's unit, for the axis.
    """
    medians = np.array([s["median_eta"] for s in schemes], dtype=float)
    finite = medians[np.isfinite(medians) & (medians > 0)]
    fig, ax = plt.subplots(figsize=(8, 4))
    if finite.size:
        bins = np.logspace(np.log10(finite.min()), np.log10(finite.max()) + 1e-9, 40)
        ax.hist(finite, bins=bins, color="0.6", label=f"{finite.size} schemes ok at least once")
        cut = finite[: min(BEST, finite.size)].max()  # the list is sorted: the best first
        ax.axvline(
            cut, color="#d73027", linestyle="--", label=f"the best {min(BEST, finite.size)}: median eta <= {cut:.3g}"
        )
        ax.set_xscale("log")
        ax.legend(fontsize=8)
    else:
        ax.text(0.5, 0.5, "no scheme was ok on any trajectory", ha="center", transform=ax.transAxes)
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel(f"median eta over the trajectories [{unit}]")
    ax.set_ylabel("schemes")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def figure_best(schemes: list[dict], edges: tuple[float, ...], path: pathlib.Path, title: str) -> None:
    """The best ``BEST`` schemes' trajectories per eta band, and those not ok, by joint names.

    Args:
        schemes: pair_study.scheme_summary's entries (with ``actuated``), best first.
        edges: eta's band edges.
        path: the PNG to write.
        title: the figure's title.
    """
    best = schemes[:BEST]
    fig, ax = plt.subplots(figsize=(12, 6), layout="constrained")  # room for the long joint lists
    y = np.arange(len(best))[::-1]
    left = np.zeros(len(best))
    for k, (label, colour) in enumerate(zip(band_labels(edges), COLOURS * 2)):
        counts = np.array([s["bands"][k] for s in best], dtype=float)
        ax.barh(y, counts, left=left, color=colour, label=f"eta {label}")
        left += counts
    missing = np.array([s["trajectories"] - s["ok"] for s in best], dtype=float)
    ax.barh(y, missing, left=left, color="0.75", label="not ok")
    ax.set_yticks(y, [f"{s['scheme']}  {s.get('actuated', '')}" for s in best], fontsize=6)
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("trajectories")
    ax.set_title(title)
    ax.legend(fontsize=7, ncol=4, loc="upper center", bbox_to_anchor=(0.5, -0.1))
    fig.savefig(path, dpi=110)
    plt.close(fig)
