"""Writing the study's results: CSV tables, the two figures, summary.json."""

from __future__ import annotations

import csv
import json
import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402


def write_csv(path: pathlib.Path, rows: list[dict]) -> None:
    if not rows:
        path.write_text("")
        return
    with open(path, "w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def _labels(records: list[dict]) -> list[str]:
    return [str(r["paper_number"]) + ("m" if r["mask"] != r["run_mask"] else "") for r in records]


def figure14(bands: list[dict], band_labels: list[str], path: pathlib.Path, title: str) -> None:
    fig, ax = plt.subplots(figsize=(max(10, len(bands) * 0.18), 4.5))
    x = np.arange(len(bands))
    bottom = np.zeros(len(bands))
    colours = ["#1a9850", "#91cf60", "#fee08b", "#fc8d59", "#d73027"]
    for label, colour in zip(band_labels, colours):
        values = np.array([b[label] for b in bands])
        ax.bar(x, values, bottom=bottom, color=colour, label=f"eta {label}", width=0.85)
        bottom += values
    failed = np.array([b["failed"] for b in bands])
    ax.bar(x, failed, bottom=bottom, color="0.7", label="closure failure / branch jump", width=0.85)
    ax.set_xticks(x, _labels(bands), rotation=90, fontsize=6)
    ax.set_xlabel("actuation scheme (Table 2 number; m: run as its mirror)")
    ax.set_ylabel("trajectories")
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))  # counts: no fractional ticks
    ax.set_title(title)
    # below the axes: inside, a legend hides the tallest bars
    ax.legend(fontsize=7, ncol=6, loc="upper center", bbox_to_anchor=(0.5, -0.28))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def figure15(violations: list[dict], path: pathlib.Path, title: str) -> None:
    fig, ax = plt.subplots(figsize=(max(10, len(violations) * 0.18), 4.5))
    x = np.arange(len(violations))
    ax.bar(x - 0.2, [v["peak"] for v in violations], width=0.4, color="#d73027", label="above peak torque")
    ax.bar(x + 0.2, [v["nominal"] for v in violations], width=0.4, color="#fc8d59", label="above nominal torque")
    ax.set_xticks(x, _labels(violations), rotation=90, fontsize=6)
    ax.set_xlabel("actuation scheme (Table 2 number; m: run as its mirror)")
    ax.set_ylabel("trajectories")
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_title(title)
    ax.legend(fontsize=8, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.28))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _clean(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None if math.isnan(value) else ("inf" if value > 0 else "-inf")
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, np.generic):
        return _clean(value.item())
    return value


def write_json(path: pathlib.Path, data: dict) -> None:
    path.write_text(json.dumps(_clean(data), indent=1))
