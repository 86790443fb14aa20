"""Pictures of the two arms without a viewer (matplotlib, Agg backend): the scene
(:mod:`nao_coop_kinematics.viz.scene`) in orthographic views.

:func:`figure` puts three views side by side (from the front, from the robot's right, from
above), all at one scale, with the torso, the links, the joints coloured by their role under
the scheme, the object from hand to hand and the grasp frames; a legend below the views says what
each colour is. :func:`draw_view` draws one view into given axes (the render of a bag uses
it frame by frame). Writing the file is the caller's.
"""

from __future__ import annotations

from dataclasses import dataclass

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch, Polygon  # noqa: E402
from matplotlib.ticker import FuncFormatter, MaxNLocator  # noqa: E402

from nao_coop_kinematics.closure.closure import ClosedChain  # noqa: E402
from nao_coop_kinematics.model.object_box import ObjectBox  # noqa: E402
from nao_coop_kinematics.model.robot_config import RobotConfig  # noqa: E402
from nao_coop_kinematics.schemes import Scheme  # noqa: E402
from nao_coop_kinematics.viz.scene import (  # noqa: E402
    ACTUATED,
    AXES,
    GRASP_NS,
    JOINTS,
    LEFT_ARM,
    LINKS,
    OBJECT,
    OBJECT_NS,
    PASSIVE,
    RIGHT_ARM,
    TORSO,
    TORSO_NS,
    Marker,
    Scene,
    SceneInputs,
)


@dataclass(frozen=True)
class View:
    """An orthographic view of the torso frame (x forward, y left, z up).

    ``horizontal``/``vertical``: (axis, sign) drawn to the right / upwards; ``depth``: (axis,
    sign) pointing at the viewer (nearer things drawn on top)."""

    name: str
    title: str
    horizontal: tuple[int, int]
    vertical: tuple[int, int]
    depth: tuple[int, int]
    xlabel: str
    ylabel: str


VIEWS = {
    "front": View(
        "front", "from the front", (1, 1), (2, 1), (0, 1), "y [m]  (robot's left to the right)", "z [m]  (up)"
    ),
    "side": View(
        "side", "from the robot's right", (0, 1), (2, 1), (1, -1), "x [m]  (forward to the right)", "z [m]  (up)"
    ),
    "top": View(
        "top", "from above", (1, 1), (0, -1), (2, 1), "y [m]  (robot's left to the right)", "x [m]  (forward is down)"
    ),
}


def project(points: np.ndarray, view: View) -> np.ndarray:
    """(n, 3) points in the torso frame -> (n, 2) picture coordinates of ``view``."""
    points = np.atleast_2d(points)
    (h, hs), (v, vs) = view.horizontal, view.vertical
    return np.column_stack([hs * points[:, h], vs * points[:, v]])


def depth(points: np.ndarray, view: View) -> float:
    axis, sign = view.depth
    return float(sign * np.mean(np.atleast_2d(points)[:, axis]))


def _turn(o, a, b) -> float:
    """z of (a - o) x (b - o): positive for a counter-clockwise turn."""
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Monotone chain hull of 2-D points, counter-clockwise."""
    pts = sorted(map(tuple, np.round(points, 12)))
    if len(pts) <= 2:
        return np.array(pts)

    def half(sequence):
        out: list = []
        for p in sequence:
            while len(out) >= 2 and _turn(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out[:-1]

    return np.array(half(pts) + half(reversed(pts)))


def box_corners(marker: Marker) -> np.ndarray:
    """The 8 corners of a CUBE marker in the torso frame."""
    x, y, z, w = marker.orientation
    # rotation from the quaternion (x, y, z, w)
    rotation = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    signs = np.array([[i, j, k] for i in (-0.5, 0.5) for j in (-0.5, 0.5) for k in (-0.5, 0.5)])
    return marker.position + (signs * marker.scale) @ rotation.T


FORCE = (0.1, 0.6, 0.2, 1.0)
FORCE_HALF_LENGTH = 0.12  # [m], drawing only


def force_lines(markers: list[Marker]) -> list[np.ndarray]:
    """The lines of the two constraint forces (eq. 24-25): through B_i along A_iB_i, as 2x3 end points.

    A_i is the U-joint centre (shoulder, the strip's second point), B_i the S-joint centre
    (elbow, its third)."""
    lines = []
    for marker in markers:
        if marker.namespace == LINKS:
            a, b = marker.points[1], marker.points[2]
            direction = (b - a) / np.linalg.norm(b - a)
            lines.append(np.array([b - FORCE_HALF_LENGTH * direction, b + FORCE_HALF_LENGTH * direction]))
    return lines


def draw_view(ax, markers: list[Marker], view: View, labels: bool = True, forces: bool = False) -> None:
    """Draw the scene's markers in one view (text markers are left to the caller); ``forces``
    adds the constraint forces' lines."""
    items = []  # (depth, draw function)
    if forces:
        for line in force_lines(markers):
            xy = project(line, view)
            items.append((depth(line, view), lambda xy=xy: ax.plot(xy[:, 0], xy[:, 1], "--", color=FORCE, lw=1.3)))
    for marker in markers:
        if marker.namespace in (TORSO_NS, OBJECT_NS) and marker.kind == "CUBE":
            corners = box_corners(marker)
            hull = convex_hull(project(corners, view))
            face = marker.colour if marker.namespace == OBJECT_NS else TORSO
            edge = "0.35" if marker.namespace == TORSO_NS else (0.6, 0.45, 0.0, 1.0)
            items.append(
                (
                    depth(corners, view),
                    lambda hull=hull, face=face, edge=edge, z=0: ax.add_patch(
                        Polygon(hull, closed=True, facecolor=face, edgecolor=edge, lw=1.2)
                    ),
                )
            )
        elif marker.namespace == LINKS:
            xy = project(marker.points, view)
            for a, b, pa in zip(xy[:-1], xy[1:], marker.points[:-1]):
                segment_depth = depth(np.vstack([pa]), view)
                items.append(
                    (
                        segment_depth,
                        lambda a=a, b=b, c=marker.colour: ax.plot(
                            [a[0], b[0]], [a[1], b[1]], "-", color=c, lw=4, solid_capstyle="round"
                        ),
                    )
                )
        elif marker.namespace == JOINTS:
            # joints sharing a centre (1-2, 3-4, 6-7, 8-9): one circle, split, the lower number left
            partner = next(
                (
                    m
                    for m in markers
                    if m.namespace == JOINTS
                    and m.id == marker.id - 1
                    and np.allclose(m.position, marker.position, atol=1e-9)
                ),
                None,
            )
            if partner is not None:
                continue
            follower = next(
                (
                    m
                    for m in markers
                    if m.namespace == JOINTS
                    and m.id == marker.id + 1
                    and np.allclose(m.position, marker.position, atol=1e-9)
                ),
                None,
            )
            xy = project(marker.position, view)[0]
            style = {"ms": 10, "mfc": marker.colour, "mec": "0.15", "mew": 1.0}
            if follower is not None:
                style.update(fillstyle="left", markerfacecoloralt=follower.colour)
            items.append((depth(marker.position, view) + 1e-3, lambda xy=xy, style=style: ax.plot(*xy, "o", **style)))
        elif marker.namespace == GRASP_NS and marker.kind == "LINE_LIST":
            xy = project(marker.points, view)
            for k in range(0, len(xy), 2):
                items.append(
                    (
                        depth(marker.points[k : k + 2], view) + 2e-3,
                        lambda a=xy[k], b=xy[k + 1], c=AXES[k // 2]: ax.plot(
                            [a[0], b[0]], [a[1], b[1]], "-", color=c, lw=1.8
                        ),
                    )
                )
    for z, (_, draw) in enumerate(sorted(items, key=lambda item: item[0])):
        artists = draw()
        for artist in artists if isinstance(artists, list) else [artists]:
            artist.set_zorder(2 + z * 1e-3)
    if labels:
        _labels(ax, markers, view)
    ax.set_aspect("equal")
    ax.set_title(view.title, fontsize=10)
    ax.set_xlabel(view.xlabel, fontsize=8)
    ax.set_ylabel(view.ylabel, fontsize=8)
    ax.tick_params(labelsize=7)
    ax.xaxis.set_major_locator(MaxNLocator(4))
    ax.yaxis.set_major_locator(MaxNLocator(5))
    # ticks in torso-frame coordinates, whatever the view's sign
    ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _, s=view.horizontal[1]: f"{s * v + 0.0:.2f}"))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _, s=view.vertical[1]: f"{s * v + 0.0:.2f}"))
    ax.grid(True, color="0.9", lw=0.6)


def _labels(ax, markers: list[Marker], view: View) -> None:
    """Names of the hands, shoulders and torso, and MDH joint numbers (front view)."""
    style = {"textcoords": "offset points", "fontsize": 7.5, "color": "0.1", "zorder": 5}
    for marker in markers:
        if marker.namespace == LINKS:
            side = "right" if marker.id == 0 else "left"
            outward = -1 if marker.id == 0 else 1  # the right arm is on the left of the front and top views
            xy = project(marker.points, view)
            if view.name == "side":
                if marker.id == 0:  # both hands in line: one label
                    ax.annotate("hands", xy[4], xytext=(8, 4), ha="left", **style)
                continue
            if view.name == "top":
                ax.annotate(f"{side} hand", xy[4], xytext=(0, -6), va="top", ha="center", **style)
            else:
                ax.annotate(
                    f"{side} hand",
                    xy[4],
                    xytext=(10 * outward, 0),
                    va="center",
                    ha="right" if outward < 0 else "left",
                    **style,
                )
            if view.name == "front":
                ax.annotate(
                    f"{side}\nshoulder",
                    xy[1],
                    xytext=(-outward * 4, -8),
                    va="top",
                    ha="left" if outward < 0 else "right",
                    **style,
                )
                first = 5 * marker.id
                arm = marker.id + 1
                for point, text in (
                    (xy[1], f"{first + 1},{first + 2} A{arm}"),
                    (xy[2], f"{first + 3},{first + 4} B{arm}"),
                    (xy[3], f"{first + 5}"),
                ):
                    ax.annotate(
                        text,
                        point,
                        xytext=(8 * outward, 6),
                        ha="center",
                        fontsize=6.5,
                        color="0.35",
                        textcoords="offset points",
                        zorder=5,
                    )
        elif marker.namespace == TORSO_NS and view.name == "side":
            ax.text(
                *project(marker.position, view)[0],
                "torso",
                ha="center",
                va="center",
                fontsize=8,
                color="0.3",
                zorder=1.5,
            )


def scene_extent(markers: list[Marker]) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper corners (torso frame) of everything the views draw."""
    points = []
    for marker in markers:
        if marker.kind == "CUBE":
            points.append(box_corners(marker))
        elif marker.kind in ("LINE_STRIP", "LINE_LIST"):
            points.append(marker.points)
        elif marker.namespace == JOINTS:
            points.append(marker.position[None])
    everything = np.vstack(points)
    return everything.min(axis=0), everything.max(axis=0)


def set_limits(ax, view: View, lower: np.ndarray, upper: np.ndarray, half: float, pad: float = 0.03) -> None:
    """The same scale in every view: a square of side 2 * half + 2 * pad about the centre."""
    corners = project(np.array([lower, upper]), view)
    centre = corners.mean(axis=0)
    ax.set_xlim(centre[0] - half - pad, centre[0] + half + pad)
    ax.set_ylim(centre[1] - half - pad, centre[1] + half + pad)


def legend_handles(box: bool = True, forces: bool = False) -> list:
    handles = [
        Line2D([], [], color=RIGHT_ARM, lw=4, label="right arm"),
        Line2D([], [], color=LEFT_ARM, lw=4, label="left arm"),
        Line2D([], [], ls="", marker="o", ms=9, mfc=ACTUATED, mec="0.15", label="actuated joint"),
        Line2D([], [], ls="", marker="o", ms=9, mfc=PASSIVE, mec="0.15", label="passive joint"),
        Patch(facecolor=TORSO, edgecolor="0.35", label="torso"),
    ]
    if box:
        handles.append(Patch(facecolor=OBJECT, edgecolor=(0.6, 0.45, 0.0), label="object, from hand to hand"))
    handles.append(Line2D([], [], color=AXES[0], lw=1.8, label="grasp frames: x, y, z in red, green, blue"))
    if forces:
        handles.append(Line2D([], [], color=FORCE, ls="--", lw=1.3, label="constraint force lines: through B along AB"))
    return handles


def figure(
    chain: ClosedChain,
    q: np.ndarray,
    title: str = "",
    config: RobotConfig | None = None,
    box: ObjectBox | None = None,
    scheme: Scheme | None = None,
    paper_number: int | None = None,
):
    """The arms at ``q`` from the front, the side and above.

    Args:
        chain: the closed chain (its model gives the frames).
        q: 10 MDH angles [rad].
        title: the figure's title (default: says what is drawn).
        config: the robot (torso, hands, joint names); None: taken from the chain's model.
        box: the grasped object, drawn from hand to hand (its ``visual``); None: no object.
        scheme: colours the actuated joints; None: every joint passive.
        paper_number: Table 2 number of ``scheme``, for the caption.

    Returns:
        The matplotlib figure.
    """
    scene = Scene(config, chain.model, box)
    markers = scene.markers(SceneInputs(q=np.asarray(q, float), scheme=scheme, paper_number=paper_number))
    fig, axes = plt.subplots(1, 3, figsize=(13, 5.6))
    lower, upper = scene_extent(markers)
    half = 0.5 * float((upper - lower).max())
    for ax, view in zip(axes, VIEWS.values()):
        draw_view(ax, markers, view, forces=True)
        set_limits(ax, view, lower, upper, half)
    if scheme is not None:
        names = ", ".join(scene.joint_names[j] for j in scheme.actuated)
        number = f" (Table 2 no. {paper_number})" if paper_number is not None else ""
        caption = f"scheme {scheme.mask}{number}: actuated {names}"
    else:
        caption = "no scheme given: every joint drawn as passive"
    fig.suptitle(title or "NAO's two arms holding the object, in NAO's torso frame", fontsize=12)
    fig.text(0.5, 0.90, caption, ha="center", fontsize=9, color="0.25")
    fig.legend(
        handles=legend_handles(box is not None and box.mass > 0, forces=True),
        loc="lower center",
        ncol=4,
        fontsize=8,
        frameon=False,
        bbox_to_anchor=(0.5, 0.04),
    )
    fig.text(
        0.5,
        0.015,
        "small numbers: MDH joints of Table 1 (1-5 right arm, 6-10 left arm); a split circle is two "
        "joints sharing a centre (U joint A: 1,2; S joint B: 3,4), the lower number on the left half",
        ha="center",
        fontsize=7.5,
        color="0.35",
    )
    fig.subplots_adjust(left=0.05, right=0.99, top=0.84, bottom=0.24, wspace=0.28)
    return fig
