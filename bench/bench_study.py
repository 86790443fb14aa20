"""The study with 300 trajectories x 71 schemes x 200 samples on this machine: wall time
(goal <= 30 s on 2 workers, stretch 15 s) and peak memory (goal <= 1 GiB), on the embedded
Dask LocalCluster. Peak memory: the largest sum of the resident sets of this process and
its children (the Dask workers), sampled every 0.2 s.

    python bench/bench_study.py [--trajectories N] [--workers N] [--name study]
"""

from __future__ import annotations

import argparse
import os
import threading
import time

import psutil
from common import write

from nao_coop_dynamics.study.study import StudySettings, run_study
from nao_coop_dynamics.study.study_config import load_study_config
from nao_coop_dynamics.study.study_jobs import default_workers
from nao_coop_kinematics.model.config_io import load_robot_config, load_table2
from nao_coop_kinematics.schemes import SchemeTable


class PeakMemory(threading.Thread):
    """Samples the resident set of this process and all its descendants."""

    def __init__(self, period: float = 0.2):
        super().__init__(daemon=True)
        self.period, self.peak, self.done = period, 0, threading.Event()

    def run(self) -> None:
        me = psutil.Process()
        while not self.done.is_set():
            total = 0
            for process in [me] + me.children(recursive=True):
                try:
                    total += process.memory_info().rss
                except psutil.Error:
                    pass
            self.peak = max(self.peak, total)
            self.done.wait(self.period)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--trajectories", type=int, default=300)
    parser.add_argument("--workers", type=int, default=min(2, default_workers()))
    parser.add_argument("--name", default="study")
    args = parser.parse_args()
    config, study, table = load_robot_config(), load_study_config(), SchemeTable(load_table2())
    settings = StudySettings(
        trajectories=args.trajectories,
        seed=0,
        schemes="admissible",
        samples=200,
        t_final=study.t_final,
        workers=args.workers,
    )
    memory = PeakMemory()
    memory.start()
    start = time.perf_counter()
    schemes, rows = run_study(config, study, table, settings)
    wall = time.perf_counter() - start
    memory.done.set()
    memory.join()
    paths = len(rows)
    result = {
        "trajectories": args.trajectories,
        "schemes": len(schemes),
        "samples": 200,
        "workers": settings.workers,
        "wall_s": wall,
        "goal_wall_s": 30.0,
        "load_average": os.getloadavg(),
        "peak_memory_mib": memory.peak / 2**20,
        "goal_memory_mib": 1024,
        "us_per_sample_per_core": wall * settings.workers / (paths * 200) * 1e6,
    }
    print(
        f"study: {args.trajectories} x {len(schemes)} x 200 in {wall:.1f} s with {settings.workers} workers "
        f"(goal <= 30 s for 300), {result['us_per_sample_per_core']:.1f} us per sample per core; peak memory "
        f"{result['peak_memory_mib']:.0f} MiB (this process and its workers; goal <= 1024); load average "
        f"{result['load_average'][0]:.1f}"
    )
    print(f"wrote {write(args.name, result)}")


if __name__ == "__main__":
    main()
