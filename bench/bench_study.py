"""The study with 300 trajectories x 71 schemes x 200 samples on this machine: wall time
(goal <= 60 s) and peak memory (goal <= 1 GiB), all cores.

    python bench/bench_study.py [--trajectories N]
"""
from __future__ import annotations

import argparse
import resource
import time

from common import write
from nao_coop_dynamics.study import StudySettings, default_workers, run_study
from nao_coop_dynamics.study_config import load_study_config
from nao_coop_kinematics.config_io import load_robot_config, load_table2
from nao_coop_kinematics.schemes import SchemeTable


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--trajectories", type=int, default=300)
    args = parser.parse_args()
    config, study, table = load_robot_config(), load_study_config(), SchemeTable(load_table2())
    settings = StudySettings(trajectories=args.trajectories, seed=0, schemes="admissible", samples=200,
                             t_final=study.t_final, workers=default_workers())
    start = time.perf_counter()
    schemes, rows = run_study(config, study, table, settings)
    wall = time.perf_counter() - start
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    children = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    paths = len(rows)
    result = {"trajectories": args.trajectories, "schemes": len(schemes), "samples": 200,
              "workers": settings.workers, "wall_s": wall, "goal_wall_s": 60.0,
              "peak_rss_parent_mib": own, "peak_rss_largest_worker_mib": children,
              "peak_memory_estimate_mib": own + settings.workers * children, "goal_memory_mib": 1024,
              "us_per_sample_per_core": wall * settings.workers / (paths * 200) * 1e6}
    print(f"study: {args.trajectories} x {len(schemes)} x 200 in {wall:.1f} s with {settings.workers} workers "
          f"(goal <= 60 s), {result['us_per_sample_per_core']:.1f} us per sample per core; peak memory about "
          f"{result['peak_memory_estimate_mib']:.0f} MiB (parent {own:.0f} + {settings.workers} x {children:.0f}; "
          f"goal <= 1024)")
    print(f"wrote {write('study', result)}")


if __name__ == "__main__":
    main()
