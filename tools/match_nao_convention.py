#!/usr/bin/env python3
"""Find the sign and offset between each MDH angle and NAO's joint angle.

With q_nao = offset + sign * q_mdh right, the transform X_j from MDH frame j to NAO's
link frame j is the same at every configuration. The offset of joint j cannot be seen
in X_j itself (a constant rotation about the axis is absorbed by X_j); it shows in the
next link, whose joint must then sit on the MDH axis j+1. So joint j is chosen, with
joint j+1 free, to make X_{j+1} constant; an arm's last joint only by X_j, its offset
being a pure convention (ties keep the first candidate, offset 0). Candidates: sign
+-1, offset in {0, +-pi/2, pi}. Prints the values for config/nao_t14.yaml
(nao_description.joints[].nao_sign, nao_offset).
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from nao_coop_kinematics.model.config_io import load_robot_config
from nao_coop_kinematics.model.mdh import forward_kinematics
from nao_coop_kinematics.model.nao_description import nao_forward_kinematics

CANDIDATES = list(itertools.product((1, -1), (0.0, math.pi / 2, -math.pi / 2, math.pi)))


def spread_of_link(config, samples, sign, offset, link: int) -> float:
    """How much X_link varies over the sampled configurations."""
    relative = []
    for q_mdh in samples:
        mdh = forward_kinematics(config.mdh, q_mdh)[link]
        nao = nao_forward_kinematics(config.nao_joints, offset + sign * q_mdh)[link]
        relative.append(np.linalg.inv(mdh) @ nao)
    return max(float(np.abs(x - relative[0]).max()) for x in relative)


def main() -> None:
    config = load_robot_config()
    samples = np.random.default_rng(1).uniform(-math.pi, math.pi, size=(6, 10))
    sign, offset = np.ones(10), np.zeros(10)
    for j in range(10):
        last_of_arm = (j + 1) % 5 == 0
        best = None
        for s, o in CANDIDATES:
            sign[j], offset[j] = s, o
            if last_of_arm:
                spread = spread_of_link(config, samples, sign, offset, j)
            else:
                spread = math.inf
                for s_next, o_next in CANDIDATES:
                    sign[j + 1], offset[j + 1] = s_next, o_next
                    spread = min(spread, spread_of_link(config, samples, sign, offset, j + 1))
            if best is None or spread < best[0] - 1e-9:
                best = (spread, s, o)
        spread, sign[j], offset[j] = best
        print(
            f"j={j + 1:2d} {config.nao_joints[j].name:15s} nao_sign={int(sign[j]):+d} "
            f"nao_offset={offset[j]:+.6f}  (spread {spread:.1e})"
        )
    worst = max(spread_of_link(config, samples, sign, offset, j) for j in range(10))
    print(f"largest spread of X_j over all links with these values: {worst:.1e}")


if __name__ == "__main__":
    main()
