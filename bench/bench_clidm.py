"""CLIDM per sample: median microseconds, and the ratio to a floor measured in the same run
on the same model (one Pinocchio rnea + computeJointJacobians). Goal: <= 4x."""

from __future__ import annotations

import statistics

import numpy as np
import pinocchio as pin
from common import timed, write

from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.objects import random_object
from nao_coop_kinematics.closure.sampling import random_grasp
from nao_coop_kinematics.model.config_io import load_robot_config
from nao_coop_kinematics.model.model import build_model, with_grasp
from nao_coop_kinematics.schemes import parse_mask


def main() -> None:
    config = load_robot_config()
    rng = np.random.default_rng(0)
    base = build_model(config)
    q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    model = with_grasp(base, q, random_object(base, q, (0.05, 0.5), (0.03, 0.15), rng))
    dynamics = ClosedLoopDynamics(model)
    scheme = parse_mask("10100-10001")
    qd, qdd, _ = dynamics.inverse_from_actuated(q, rng.normal(size=4), rng.normal(size=4), scheme)
    data = model.createData()

    def floor():
        pin.rnea(model, data, q, qd, qdd)
        pin.computeJointJacobians(model, data, q)

    clidm, base_times = [], []
    for _ in range(30):  # interleaved, so that both see the same machine load
        clidm += timed(lambda: dynamics.inverse(q, qd, qdd, scheme), 200)
        base_times += timed(floor, 200)
    median_us, floor_us = statistics.median(clidm) * 1e6, statistics.median(base_times) * 1e6
    result = {"median_us": median_us, "floor_us": floor_us, "ratio_to_floor": median_us / floor_us, "goal_ratio": 4.0}
    print(
        f"CLIDM: {median_us:.1f} us per sample (median); floor (rnea + computeJointJacobians) {floor_us:.2f} us; "
        f"ratio {result['ratio_to_floor']:.1f} (goal <= 4)"
    )
    print(f"wrote {write('clidm', result)}")


if __name__ == "__main__":
    main()
