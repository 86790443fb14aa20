"""Writing the redundant study's figure (files: the CSV and JSON writers of :mod:`study_io`)."""

from __future__ import annotations

import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def figure_redundant(rows: list[dict], summary: dict, path: pathlib.Path, title: str) -> None:
    """Top: eta of the k-motor set over eta of the minimal scheme on the same path, per added
    joint(s) (box plot: quartiles, whiskers at 5 and 95 %, log scale). Bottom: minimal paths
    over the peak torque, and those the k-motor set serves within it, per added joint(s)."""
    pairs = [r for r in rows if r["mask"] != ""]
    added = list(summary["by_added"])
    ratios = [
        [
            r["eta"] / r["eta_minimal"]
            for r in pairs
            if r["added"] == a and np.isfinite(r["eta"]) and r["eta_minimal"] > 0
        ]
        for a in added
    ]
    fig, (left, right) = plt.subplots(2, 1, figsize=(max(8, 0.28 * len(added) + 3), 8))
    left.boxplot([r if r else [np.nan] for r in ratios], whis=(5, 95), showfliers=False)
    left.set_yscale("log")
    left.axhline(1.0, color="0.5", lw=0.8)
    left.set_xticks(np.arange(1, len(added) + 1), added, rotation=90 if len(added) > 12 else 0, fontsize=7)
    left.set_xlabel("joint(s) added to the 4-motor scheme")
    left.set_ylabel("eta (k motors) / eta (4 motors), same path")
    over = [summary["by_added"][a]["minimal_over_peak"] for a in added]
    fixed = [summary["by_added"][a]["fixed"] for a in added]
    x = np.arange(len(added))
    right.bar(x - 0.2, over, width=0.4, color="#d73027", label="4 motors: over peak torque")
    right.bar(x + 0.2, fixed, width=0.4, color="#1a9850", label="k motors: within the peak")
    right.set_xticks(x, added, rotation=90 if len(added) > 12 else 0, fontsize=7)
    right.set_xlabel("joint(s) added")
    right.set_ylabel("(trajectory, 4-motor scheme) paths")
    right.legend(fontsize=7)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def read_rows(path: pathlib.Path) -> list[dict]:
    """The rows of a rows.csv back, typed (to redraw the figure or re-summarize)."""
    import csv

    def typed(key: str, value: str):
        if key in ("trajectory",):
            return int(value)
        if value in ("True", "False"):
            return value == "True"
        if key in ("minimal_mask", "status", "mask", "added"):
            return value
        return float(value) if value != "" else float("nan")

    with open(path, newline="") as stream:
        return [{k: typed(k, v) for k, v in row.items()} for row in csv.DictReader(stream)]
