"""A 3-D picture of the two arms at a configuration (matplotlib, Agg backend).

Draws the links, the object (between the hands), the points A1, A2, B1, B2, the object frame and the two constraint
forces (their lines, through B1 along A1B1 and through B2 along A2B2, eq. 24-25).
Writing the file is the caller's: :func:`figure` returns the matplotlib figure.
"""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .closure import ClosedChain  # noqa: E402


def figure(chain: ClosedChain, q: np.ndarray, title: str = ""):
    axes_, points, named, origin = chain.joint_axes(q)
    del axes_
    placement = chain.data.oMf[chain.frame_10]
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    base = np.array([0.0, 0.0, points[0][2]])
    for arm, colour in ((0, "tab:red"), (1, "tab:blue")):
        # torso centre, A (frames 1-2), elbow (frame 3), B (frames 4), wrist (frame 5 origin)
        chain_points = np.vstack([base, points[arm * 5 + 1], points[arm * 5 + 2], points[arm * 5 + 3],
                                  points[arm * 5 + 4]])
        ax.plot(*chain_points.T, "-o", color=colour, ms=3, label=("right arm" if arm == 0 else "left arm"))
    # the object: rigid between the two hands (frames 5 and 10), its frame at frame 10 = 11
    ax.plot(*np.array([points[4], points[9]]).T, "-", color="0.4", lw=5, alpha=0.6, label="object")
    for name, p in named.items():
        ax.scatter(*p, color="k", s=20)
        ax.text(*p, f" {name}", fontsize=9)
    for a, b in (("A1", "B1"), ("A2", "B2")):
        direction = named[b] - named[a]
        direction /= np.linalg.norm(direction)
        line = np.array([named[b] - 0.12 * direction, named[b] + 0.12 * direction])
        ax.plot(*line.T, "--", color="tab:green", lw=1.5)
    ax.plot([], [], "--", color="tab:green", label="constraint forces")
    for k, colour in enumerate(("r", "g", "b")):
        tip = origin + 0.04 * placement.rotation[:, k]
        ax.plot(*np.array([origin, tip]).T, color=colour, lw=2)
    ax.text(*origin, "  object", fontsize=9)
    everything = np.vstack([points, origin, base])
    centre = everything.mean(axis=0)
    half = (everything.max(axis=0) - everything.min(axis=0)).max() / 2 + 0.03
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_xlabel("x0 [m]")
    ax.set_ylabel("y0 [m]")
    ax.set_zlabel("z0 [m]")
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=25, azim=-115)
    ax.set_title(title or "NAO arms holding an object")
    ax.legend(loc="upper left", fontsize=8)
    return fig
