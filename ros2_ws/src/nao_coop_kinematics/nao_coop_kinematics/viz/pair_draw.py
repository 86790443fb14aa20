"""Pictures of a described pair of arms (model/arm_pair.py) without a viewer (matplotlib, Agg
backend), in the orthographic views of :mod:`nao_coop_kinematics.viz.draw`.

:func:`pair_points` places everything drawn at a configuration with Pinocchio: each arm's
joint origins base to tip then its tip, the grasp frame (where the second tip holds the object:
it coincides with the second tip when the loop is closed) and the object's frame.
:func:`object_span` is the object as a viewer draws it: a box from the first tip to the grasp,
both hands holding its ends, its cross-section from the box of uniform density with the
object's inertia (``object_visual.inertia_sides``; a description gives no shape). :func:`figure` draws
the three views side by side at one scale, the actuated joints coloured; writing the file is
the caller's.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pinocchio as pin  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch, Polygon  # noqa: E402
from matplotlib.ticker import FuncFormatter, MaxNLocator  # noqa: E402

from nao_coop_kinematics.model.arm_pair import ArmPair  # noqa: E402
from nao_coop_kinematics.model.object_visual import SpanBox, pair_span  # noqa: E402
from nao_coop_kinematics.schemes import joint_mask  # noqa: E402
from nao_coop_kinematics.viz.draw import VIEWS, View, convex_hull, project, set_limits  # noqa: E402
from nao_coop_kinematics.viz.scene import ACTUATED, LEFT_ARM, OBJECT, PASSIVE, RIGHT_ARM  # noqa: E402

ARM_COLOURS = (RIGHT_ARM, LEFT_ARM)  # first, second (NAO's pictures draw the first arm, its right, in red)
ARM_GIDS = ("first arm", "second arm")  # the polylines' gid: how a test finds them
TIP, GRASP, BASE, EDGE = "0.1", (0.6, 0.1, 0.6, 1.0), "0.45", (0.6, 0.45, 0.0, 1.0)
SAME_PLACE = 1e-6  # [m] joints closer than this share one drawn centre (concentric circles)


@dataclass(frozen=True)
class PairPoints:
    """What a picture of the pair shows, in the base's frame [m].

    arms: per arm, its joint origins base to tip and then its tip, shape (n_arm + 1, 3).
    tips: the two tips, (2, 3). grasp: where the second tip holds the object, (3,).
    object: the object's frame (on the first tip).
    """

    arms: tuple[np.ndarray, np.ndarray]
    tips: np.ndarray
    grasp: np.ndarray
    object: pin.SE3


def pair_points(pair: ArmPair, q: np.ndarray) -> PairPoints:
    """The joints, tips, grasp and object of ``pair`` at ``q``.

    Args:
        pair: the described pair.
        q: its N joint angles, description order [rad].

    Returns:
        The points, from Pinocchio's forward kinematics of ``pair.model``.
    """
    model = pair.model
    data = model.createData()
    pin.forwardKinematics(model, data, pair.to_pinocchio(np.asarray(q, float)))
    pin.updateFramePlacements(model, data)
    tips = np.array([data.oMf[f].translation for f in pair.tip_frames])
    arms = tuple(
        np.vstack([[data.oMi[model.getJointId(pair.joint_names[j])].translation for j in joints], tips[k]])
        for k, joints in enumerate(pair.arms)
    )
    return PairPoints(
        arms=(arms[0], arms[1]),
        tips=tips,
        grasp=data.oMf[pair.grasp_frame].translation.copy(),
        object=pin.SE3(data.oMf[pair.object_frame]),
    )


def object_span(pair: ArmPair, points: PairPoints) -> SpanBox | None:
    """The object as drawn (:func:`object_visual.pair_span`): the box from the first tip to the
    grasp frame; None when the two coincide."""
    return pair_span(pair.description.object, points.tips[0], points.grasp)


def _groups(points: np.ndarray) -> list[list[int]]:
    """Consecutive joints of one arm at one centre (a U joint's two axes...), as index lists."""
    groups: list[list[int]] = []
    for i, point in enumerate(points):
        if groups and np.linalg.norm(point - points[groups[-1][0]]) < SAME_PLACE:
            groups[-1].append(i)
        else:
            groups.append([i])
    return groups


def draw_pair_view(
    ax,
    pair: ArmPair,
    points: PairPoints,
    view: View,
    actuated: Sequence[int] = (),
    box: np.ndarray | None = None,
    numbers: bool = False,
) -> None:
    """One view of the pair into ``ax``.

    Args:
        ax: matplotlib axes.
        pair: the described pair (its joints and arms).
        points: :func:`pair_points` at the configuration drawn.
        view: one of ``viz.draw.VIEWS``.
        actuated: the actuated joints (description order), drawn in the actuated colour.
        box: :func:`object_span`'s corners; None: the object's frame as a marker.
        numbers: write the joints' numbers (1-based, description order) beside them.
    """
    chosen = set(actuated)
    if box is not None:
        ax.add_patch(Polygon(convex_hull(project(box, view)), closed=True, facecolor=OBJECT, edgecolor=EDGE, zorder=1))
    else:
        ax.plot(*project(points.object.translation, view)[0], "s", ms=9, mfc=OBJECT, mec=EDGE, zorder=1)
    ax.plot(*project(np.zeros(3), view)[0], "s", ms=5, color=BASE, zorder=1.5)
    # the object is rigid from its frame to the second grasp: the link that closes the chain
    xy = project(np.array([points.object.translation, points.grasp]), view)
    ax.plot(xy[:, 0], xy[:, 1], "--", color=EDGE, lw=1.4, zorder=1.2)
    for k, joints in enumerate(pair.arms):
        xy = project(points.arms[k], view)
        ax.plot(
            xy[:, 0], xy[:, 1], "-", color=ARM_COLOURS[k], lw=3.5, solid_capstyle="round", zorder=2, gid=ARM_GIDS[k]
        )
        for group in _groups(points.arms[k][:-1]):
            # one centre, several joints: concentric circles, the first outermost
            for ring, i in enumerate(group):
                colour = ACTUATED if joints[i] in chosen else PASSIVE
                ax.plot(*xy[i], "o", ms=10 - 3 * ring, mfc=colour, mec="0.15", mew=0.8, zorder=3 + ring * 0.01)
            if numbers:
                ax.annotate(
                    ",".join(str(joints[i] + 1) for i in group),
                    xy[group[0]],
                    xytext=(6, 5),
                    textcoords="offset points",
                    fontsize=6.5,
                    color="0.3",
                    zorder=5,
                )
    for k, tip in enumerate(points.tips):
        ax.plot(*project(tip, view)[0], "D", ms=5.5, mfc=ARM_COLOURS[k], mec=TIP, zorder=4)
    ax.plot(*project(points.grasp, view)[0], "+", ms=12, mew=1.6, color=GRASP, zorder=4.5)
    _style(ax, view)


def _base_axes(label: str) -> str:
    """A view's axis label for a base frame: NAO's torso words say which way is +x, +y."""
    return label.replace("robot's left", "+y").replace("forward", "+x")


def _style(ax, view: View) -> None:
    ax.set_aspect("equal")
    ax.set_title(view.title, fontsize=10)
    ax.set_xlabel(_base_axes(view.xlabel), fontsize=8)
    ax.set_ylabel(_base_axes(view.ylabel), fontsize=8)
    ax.tick_params(labelsize=7)
    ax.xaxis.set_major_locator(MaxNLocator(4))
    ax.yaxis.set_major_locator(MaxNLocator(5))
    # ticks in base-frame coordinates, whatever the view's sign
    ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _, s=view.horizontal[1]: f"{s * v + 0.0:.2f}"))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _, s=view.vertical[1]: f"{s * v + 0.0:.2f}"))
    ax.grid(True, color="0.9", lw=0.6)


def legend_handles(box: bool) -> list:
    return [
        Line2D([], [], color=ARM_COLOURS[0], lw=3.5, label="first arm"),
        Line2D([], [], color=ARM_COLOURS[1], lw=3.5, label="second arm"),
        Line2D([], [], ls="", marker="o", ms=9, mfc=ACTUATED, mec="0.15", label="actuated joint"),
        Line2D([], [], ls="", marker="o", ms=9, mfc=PASSIVE, mec="0.15", label="passive joint"),
        Line2D([], [], ls="", marker="D", ms=5.5, mfc="white", mec=TIP, label="tips"),
        Line2D([], [], ls="", marker="+", ms=11, mew=1.6, color=GRASP, label="grasp: where the second tip holds"),
        Patch(facecolor=OBJECT, edgecolor=EDGE, label="object, from hand to hand")
        if box
        else Line2D([], [], ls="", marker="s", ms=8, mfc=OBJECT, mec=EDGE, label="object's frame"),
        Line2D([], [], ls="", marker="s", ms=5, color=BASE, label="base frame's origin"),
        Line2D([], [], ls="--", lw=1.4, color=EDGE, label="the object from its frame to the grasp"),
    ]


def figure(pair: ArmPair, q: np.ndarray, actuated: Sequence[int] | None = None, title: str = ""):
    """The pair at ``q`` from the front, the side and above, in the base's frame.

    Args:
        pair: the described pair.
        q: its N joint angles, description order [rad].
        actuated: the actuated joints (0-based, description order); None: every joint passive.
        title: the figure's title (default: names the robot and its base).

    Returns:
        The matplotlib figure (the caller saves and closes it).
    """
    points = pair_points(pair, q)
    span = object_span(pair, points)
    box = None if span is None else span.corners()
    everything = np.vstack([*points.arms, points.grasp[None], points.object.translation[None], np.zeros((1, 3))])
    if box is not None:
        everything = np.vstack([everything, box])
    lower, upper = everything.min(axis=0), everything.max(axis=0)
    half = 0.5 * float((upper - lower).max())
    fig, axes = plt.subplots(1, 3, figsize=(13, 5.6))
    for ax, view in zip(axes, VIEWS.values()):
        draw_pair_view(ax, pair, points, view, actuated or (), box, numbers=view.name == "front")
        set_limits(ax, view, lower, upper, half, pad=0.08 * half + 0.01)
    if actuated is not None:
        names = ", ".join(pair.joint_names[j] for j in actuated)
        caption = f"scheme {joint_mask(actuated, pair.n, pair.n_first)}: actuated {names}"
    else:
        caption = "no scheme given: every joint drawn as passive"
    fig.suptitle(title or f"{pair.name}: the two arms holding the object, in the frame of {pair.reduced.base}")
    fig.text(0.5, 0.90, caption, ha="center", fontsize=9, color="0.25")
    fig.legend(
        handles=legend_handles(box is not None),
        loc="lower center",
        ncol=5,
        fontsize=8,
        frameon=False,
        bbox_to_anchor=(0.5, 0.07),
    )
    # the numbers of the front view, named: one line per arm
    for k, joints in enumerate(pair.arms):
        names = ", ".join(f"{j + 1} {pair.joint_names[j]}" for j in joints)
        fig.text(0.5, 0.04 - 0.022 * k, f"{ARM_GIDS[k]}: {names}", ha="center", fontsize=7, color="0.35")
    fig.subplots_adjust(left=0.05, right=0.99, top=0.84, bottom=0.27, wspace=0.28)
    return fig
