"""The census of every shipped robot description (analysis/pair_census.py): compute time of the
mobility and of the C(N, m) schemes' verdicts over 40 random configurations, the model built
beforehand; and the whole command (`nao-coop schemes --robot baxter --format json --samples 40`,
start-up included) against a plain numpy floor measured in the same run: the same 40 samples'
SVDs of all 3003 N_A, one by one (what a census without the batched test costs).
Goal (issue 24): Baxter's 3003 schemes in <= 1 s of compute.

    python bench/bench_pair_census.py
"""

from __future__ import annotations

import itertools
import pathlib
import statistics
import subprocess
import sys
import time

import numpy as np
from common import write

from nao_coop_kinematics.analysis.pair_census import closed_samples, mobility, pair_census
from nao_coop_kinematics.closure.pair_constraint import constraint_jacobian, scaled
from nao_coop_kinematics.model.arm_pair import build_arm_pair
from nao_coop_kinematics.model.robot_description import load_description

CONFIG = pathlib.Path(__file__).resolve().parents[1] / "config"
SAMPLES, REPEAT = 40, 3


def floor_one_by_one(pair, m: int) -> float:
    """The unbatched census: each scheme's N_A SVD at each sample, in a Python loop [s]."""
    data = pair.model.createData()
    schemes = list(itertools.combinations(range(pair.n), m))
    start = time.perf_counter()
    for q in closed_samples(pair, SAMPLES, 0):
        _, _, vt = np.linalg.svd(scaled(constraint_jacobian(pair, data, q), pair.length_scale))
        basis = vt[-m:].T
        for scheme in schemes:
            np.linalg.svd(basis[list(scheme)], compute_uv=False)
    return time.perf_counter() - start


def main() -> None:
    robots = {}
    for path in sorted((CONFIG / "robots").glob("*.yaml")):
        pair = build_arm_pair(load_description(path.stem, CONFIG))
        times = []
        for _ in range(REPEAT):
            start = time.perf_counter()
            census = pair_census(pair, SAMPLES, 0, mobility(pair))
            times.append(time.perf_counter() - start)
        robots[pair.name] = {
            "joints": pair.n,
            "m": census.mobility.m,
            "schemes": len(census.verdicts),
            "admissible": len(census.admissible),
            "compute_s_median": statistics.median(times),
            "compute_s_min": min(times),
        }
        print(
            f"{pair.name:14s} N {pair.n:2d} m {census.mobility.m}  {len(census.verdicts):5d} schemes "
            f"({len(census.admissible)} admissible)  compute {min(times):.3f} s (median {statistics.median(times):.3f})"
        )
    baxter = build_arm_pair(load_description("baxter", CONFIG))
    floor = floor_one_by_one(baxter, robots["baxter"]["m"])
    command = [sys.executable, "-m", "nao_coop_dynamics.cli.main", "schemes", "--robot", "baxter", "--format", "json"]
    command += ["--samples", str(SAMPLES)]
    start = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    whole = time.perf_counter() - start
    ratio = robots["baxter"]["compute_s_min"] / floor
    print(f"baxter: the one-by-one floor {floor:.2f} s; batched {ratio:.3f} of it; the whole command {whole:.2f} s")
    print(f"goal: baxter's census in <= 1 s of compute: {robots['baxter']['compute_s_min']:.3f} s")
    write(
        "pair_census",
        {
            "samples": SAMPLES,
            "robots": robots,
            "baxter_floor_one_by_one_s": floor,
            "baxter_command_s": whole,
            "baxter_ratio_to_floor": ratio,
            "goal_s": 1.0,
        },
    )


if __name__ == "__main__":
    main()
