"""An animation of a recorded run: the scene from the front and from above, the active
scheme, eta, the margin and the tracking error, and a timeline of the scheme segments with
the switch moments. Pure: builds the matplotlib animation from a run's series
(:mod:`run_series`); saving it (GIF, MP4) is the caller's.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.animation import FuncAnimation  # noqa: E402

from nao_coop_dynamics.report.demo_plot import SEGMENT_COLOURS  # noqa: E402
from nao_coop_dynamics.report.run_series import RunSeries  # noqa: E402
from nao_coop_kinematics.viz.draw import VIEWS, set_limits  # noqa: E402
from nao_coop_kinematics.viz.scene import SceneInputs, margin_colour  # noqa: E402

SWITCH_NOTICE = 0.4  # s of run time the "switched" notice stays up


def _last_at(times: np.ndarray, values, t: float):
    """The last value at or before ``t`` (None before the first)."""
    if len(times) == 0:
        return None
    k = int(np.searchsorted(times, t, side="right")) - 1
    return None if k < 0 else values[k]


def frame_times(series: RunSeries, fps: float, speed: float) -> np.ndarray:
    """Run times shown, ``speed`` run seconds per second of video at ``fps`` frames per second."""
    end = float(series.t[-1]) if len(series.t) else 0.0
    return np.append(np.arange(0.0, end, speed / fps), end)


def inputs_at(series: RunSeries, arms, t: float, margin: float) -> SceneInputs:
    """The frame's inputs at run time ``t``: the latest of each series (``arms``: report/render_arms.py)."""
    q_message = _last_at(series.t, series.q, t)
    segment = series.segment_at(t)
    return SceneInputs(
        q=None if q_message is None else arms.from_message(q_message),
        scheme=None if segment is None else arms.parse(segment.mask),
        paper_number=None if segment is None or segment.paper_number <= 0 else segment.paper_number,
        eta=_last_at(series.status_t, series.eta, t),
        sigma=_last_at(series.sigma_t, series.sigma, t),
        margin=margin,
        tracking_error=_last_at(series.status_t, series.tracking_error, t),
        saturated_joints=_last_at(series.status_t, series.saturated_joints, t) or (),
    )


def animation(
    series: RunSeries,
    arms,
    fps: float = 15.0,
    speed: float = 1.0,
    margin: float = 1e-2,
    title: str = "",
):
    """The animation of a run.

    Args:
        series: the run (``run_series.run_series``), in the order of ``arms.joint_names``.
        arms: draws a frame (report/render_arms.py: NAO's ``NaoArms``, a described pair's ``PairArms``).
        fps: frames per second of the video.
        speed: run seconds per video second (< 1: slow motion).
        margin: singularity threshold the margin is shown against.
        title: the figure title.

    Returns:
        (figure, FuncAnimation, number of frames).
    """
    times = frame_times(series, fps, speed)
    fig = plt.figure(figsize=(10, 6.4))
    grid = fig.add_gridspec(
        3, 2, height_ratios=[5.2, 0.9, 0.55], hspace=0.45, wspace=0.22, left=0.08, right=0.98, top=0.86, bottom=0.07
    )
    views = [fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])]
    status = fig.add_subplot(grid[1, :])
    timeline = fig.add_subplot(grid[2, :])
    # one scale for the whole run: the extent over a few frames
    extents = [arms.extent(inputs_at(series, arms, t, margin)) for t in times[:: max(1, len(times) // 6)]]
    lower = np.min([e[0] for e in extents], axis=0)
    upper = np.max([e[1] for e in extents], axis=0)
    half = 0.5 * float((upper - lower).max())
    for k, segment in enumerate(series.segments):
        timeline.axvspan(segment.start, segment.end, color=SEGMENT_COLOURS[k % len(SEGMENT_COLOURS)])
        narrow = segment.end - segment.start < 0.15 * max(float(times[-1]), 1e-9)
        # a narrow segment is named above the bar, from its start
        timeline.text(
            segment.start if narrow else 0.5 * (segment.start + segment.end),
            1.12 if narrow else 0.5,
            f"scheme {segment.label}",
            ha="left" if narrow else "center",
            va="bottom" if narrow else "center",
            fontsize=7.5,
            transform=timeline.get_xaxis_transform(),
        )
        if k > 0:
            timeline.axvline(segment.start, color="#c00000", lw=1.5)
    end = float(times[-1]) if times[-1] > 0 else 1.0
    timeline.set_xlim(0.0, end)
    timeline.set_yticks([])
    timeline.set_xlabel("run time [s] (red: scheme switches)", fontsize=8)
    timeline.tick_params(labelsize=7)
    cursor = timeline.axvline(0.0, color="k", lw=2)
    status.axis("off")
    texts = [
        status.text(0.0, 1.0 - 0.34 * k, "", fontsize=8.5, va="top", transform=status.transAxes, family="monospace")
        for k in range(3)
    ]
    notice = status.text(
        1.0,
        1.0 - 0.34 * 2,
        "",
        fontsize=9,
        va="top",
        ha="right",
        color="#c00000",
        weight="bold",
        transform=status.transAxes,
    )
    handles = arms.legend()
    fig.legend(
        handles=handles,
        loc="upper center",
        ncol=7 if len(handles) <= 7 else (len(handles) + 1) // 2,  # a pair's nine in two rows
        fontsize=7,
        frameon=False,
        bbox_to_anchor=(0.5, 0.965),
        handlelength=1.5,
        columnspacing=1.0,
    )
    fig.suptitle(title, fontsize=10, y=0.995)
    switches = [(s.start, series.segments[k - 1].mask, s.mask) for k, s in enumerate(series.segments) if k > 0]

    def draw(index: int):
        t = float(times[index])
        inputs = inputs_at(series, arms, t, margin)
        for ax, view in zip(views, (VIEWS["front"], VIEWS["top"])):
            ax.cla()
            arms.draw(ax, inputs, view)
            set_limits(ax, view, lower, upper, half)
        scheme = inputs.scheme
        names = ", ".join(arms.joint_names[j] for j in scheme.actuated) if scheme is not None else "-"
        number = f" (Table 2 no. {inputs.paper_number})" if inputs.paper_number else ""
        texts[0].set_text(f"t = {t:5.2f} s   scheme {scheme.mask if scheme else '-'}{number}: {names}")
        eta = "-" if inputs.eta is None else f"{inputs.eta:.3f} N^2 m^2 s"
        error = (
            "-"
            if inputs.tracking_error is None or not np.isfinite(inputs.tracking_error)
            else f"{inputs.tracking_error:.1e} rad"
        )
        saturated = f"   SATURATED: {', '.join(inputs.saturated_joints)}" if inputs.saturated_joints else ""
        texts[1].set_text(f"eta so far {eta}   tracking error {error}{saturated}")
        texts[1].set_color("#c00000" if saturated else "0.1")
        sigma = "-" if inputs.sigma is None else f"{inputs.sigma:.3f}"
        texts[2].set_text(f"singularity margin sigma_min {sigma} (limit {margin:g})")
        texts[2].set_color(margin_colour(inputs.sigma, margin) if inputs.sigma is not None else "0.1")
        recent = [s for s in switches if 0.0 <= t - s[0] < SWITCH_NOTICE]
        notice.set_text(f"switched {recent[-1][1]} -> {recent[-1][2]}" if recent else "")
        cursor.set_xdata([t, t])
        return []

    return fig, FuncAnimation(fig, draw, frames=len(times), blit=False), len(times)
