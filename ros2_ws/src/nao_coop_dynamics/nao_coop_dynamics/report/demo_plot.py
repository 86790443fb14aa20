"""The demo's plot from a run's series (:mod:`run_series`): for each joint the run actuated,
reference against measured; the tracking error; eta; the scheme segments shaded and named in
every panel; the legend to the right, outside the data. Returns the figure; saving it is the
caller's.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

from nao_coop_dynamics.report.run_series import RunSeries  # noqa: E402

SEGMENT_COLOURS = ("#dbe9f6", "#fde2c8", "#dff0d8", "#ecdff0")
MEASURED, REFERENCE = "#1f4e79", "#e07b00"


def _shade(ax, series: RunSeries) -> None:
    for k, segment in enumerate(series.segments):
        ax.axvspan(segment.start, segment.end, color=SEGMENT_COLOURS[k % len(SEGMENT_COLOURS)], lw=0, zorder=0)
        if k > 0:
            ax.axvline(segment.start, color="0.3", ls="--", lw=0.9, zorder=1)


def figure(series: RunSeries, title: str = ""):
    """The demo plot.

    Args:
        series: the run (``run_series.run_series`` of a bag's messages).
        title: the figure title (default: says what the run is).

    Returns:
        The matplotlib figure.
    """
    joints = series.actuated_ever() or list(range(len(series.names)))
    rows = len(joints) + 2
    fig, axes = plt.subplots(
        rows,
        1,
        figsize=(11, 1.25 * len(joints) + 4.2),
        sharex=True,
        gridspec_kw={"height_ratios": [1.0] * len(joints) + [1.3, 1.3]},
    )
    for ax, j in zip(axes, joints):
        _shade(ax, series)
        roles = [s.label.split(":")[0] for s in series.segments if s.mask.replace("-", "")[j] == "1"]
        # the reference as a wide light band, the measured angle a thin line inside it: both
        # stay visible when they agree to a milliradian
        if len(series.ref_t):
            ax.plot(
                series.ref_t,
                series.ref_q[:, j],
                "-",
                color=REFERENCE,
                lw=4.5,
                alpha=0.55,
                zorder=3,
                solid_capstyle="butt",
            )
        ax.plot(series.t, series.q[:, j], "-", color=MEASURED, lw=1.1, zorder=4)
        ax.set_ylabel(
            f"{series.names[j]} [rad]\njoint {j + 1}, actuated\nin {', '.join(roles) or 'no segment'}",
            fontsize=7.5,
            rotation=0,
            ha="right",
            va="center",
        )
        ax.tick_params(labelsize=7)
        ax.margins(y=0.25)
    error_ax, eta_ax = axes[-2], axes[-1]
    _shade(error_ax, series)
    if len(series.status_t):
        error = np.where(series.tracking_error > 0, series.tracking_error, np.nan)
        error_ax.semilogy(series.status_t, error, "-", color="0.15", lw=1.2, zorder=3)
        saturated = series.saturated.astype(bool)
        if saturated.any():
            error_ax.plot(series.status_t[saturated], error[saturated], "v", color="#c00000", ms=4, zorder=4)
        _shade(eta_ax, series)
        eta_ax.plot(series.status_t, series.eta, "-", color="#5b2a86", lw=1.4, zorder=3)
    error_ax.set_ylabel("tracking error\n[rad]", fontsize=8, rotation=0, ha="right", va="center")
    eta_ax.set_ylabel("eta so far\n[N² m² s]", fontsize=8, rotation=0, ha="right", va="center")
    error_ax.set_title(
        "tracking error: norm of q_ref - q over the actuated joints (log scale)", fontsize=8, loc="left", pad=3
    )
    eta_ax.set_title("eta: power loss integrated since the controller started (eq. 48)", fontsize=8, loc="left", pad=3)
    for ax in (error_ax, eta_ax):
        ax.tick_params(labelsize=7)
    eta_ax.set_xlabel("time [s]  (joint_states stamps; simulated time in a lock-step run)", fontsize=8)
    eta_ax.set_xlim(0.0, float(series.t[-1]) if len(series.t) else 1.0)
    # the segments named above the top panel
    top = axes[0]
    span = float(series.t[-1]) if len(series.t) and series.t[-1] > 0 else 1.0
    for segment in series.segments:
        if segment.end - segment.start < 0.15 * span:
            continue  # too narrow to name in place: the legend names it
        middle = 0.5 * (segment.start + segment.end)
        top.annotate(
            f"scheme {segment.label}",
            (middle, 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(0, 4),
            textcoords="offset points",
            ha="center",
            va="bottom",
            fontsize=8,
        )
    handles = [
        Line2D([], [], color=MEASURED, lw=1.1, label="measured"),
        Line2D([], [], color=REFERENCE, lw=4.5, alpha=0.55, label="reference"),
        Line2D([], [], color="0.3", ls="--", lw=0.9, label="scheme switch (driver applied)"),
    ]
    if len(series.saturated) and series.saturated.any():
        handles.append(Line2D([], [], ls="", marker="v", color="#c00000", label="torque saturated"))
    handles += [
        Patch(color=SEGMENT_COLOURS[k % len(SEGMENT_COLOURS)], label=f"scheme {s.label}")
        for k, s in enumerate(series.segments)
    ]
    fig.suptitle(title or "nao-coop demo: closed-chain tracking with a live scheme switch", fontsize=11, y=0.995)
    top_inches = 0.95  # title and legend above the panels, outside the data
    height = fig.get_figheight()
    fig.legend(
        handles=handles, loc="upper center", bbox_to_anchor=(0.55, 1 - 0.3 / height), ncol=3, fontsize=8, frameon=False
    )
    fig.subplots_adjust(left=0.17, right=0.98, top=1 - top_inches / height, bottom=0.5 / height, hspace=0.22)
    return fig
