"""The study of described robots (study/pair_study.py), whole commands on this machine:

- ``nao-coop --robot baxter study --mode shared --trajectories 300``: 3003 schemes on one motion
  per trajectory (goal, issue 24: <= 120 s);
- ``nao-coop --robot so101_pair study --mode shared --trajectories 300``;
- ``nao-coop --robot so101_pair study --mode per-scheme --trajectories 300``: 209 schemes, each
  on its own path in the compiled kernel (goal: <= 30 s);
- the floor, in the same run: the shared mode's torques of all 3003 schemes by one numpy solve
  per scheme and sample, against the expansion of minors (model/every_scheme_torques.py).

    python bench/bench_pair_study.py [--quick]
"""

from __future__ import annotations

import itertools
import json
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np
from common import write

from nao_coop_dynamics.model.every_scheme_torques import EverySchemeTorques

QUICK = "--quick" in sys.argv
TRAJECTORIES = 20 if QUICK else 300


def study(robot: str, mode: str, trajectories: int) -> dict:
    """One study command, timed whole; its summary.json's figures."""
    with tempfile.TemporaryDirectory() as out:
        command = [sys.executable, "-m", "nao_coop_dynamics.cli.main", "--robot", robot, "study", "--mode", mode]
        command += ["--trajectories", str(trajectories), "--out", out]
        start = time.perf_counter()
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
        whole = time.perf_counter() - start
        summary = json.loads((pathlib.Path(out) / "summary.json").read_text())
    return {
        "robot": robot,
        "mode": mode,
        "trajectories": trajectories,
        "schemes": summary["schemes"],
        "workers": summary["workers"],
        "command_s": whole,
        "study_s": summary["wall_time_s"],
        "not_ok": summary["not_ok"],
        "rows": summary["rows"],
    }


def torque_floor(samples: int = 20) -> dict:
    """3003 schemes x ``samples``: one numpy solve each, against the minors' expansion [s]."""
    rng = np.random.default_rng(0)
    n, m = 14, 8
    schemes = np.array(list(itertools.combinations(range(n), m)))
    basis, g = np.linalg.qr(rng.normal(size=(samples, n, m)))[0], rng.normal(size=(samples, m))
    start = time.perf_counter()
    for k in range(samples):
        np.linalg.solve(np.swapaxes(basis[k][schemes], 1, 2), np.broadcast_to(g[k], (len(schemes), m))[..., None])
    floor = time.perf_counter() - start
    torques = EverySchemeTorques(n, m, schemes)
    start = time.perf_counter()
    torques(basis, g)
    return {"samples": samples, "batched_solve_s": floor, "minors_s": time.perf_counter() - start}


def main() -> None:
    runs = [study("baxter", "shared", TRAJECTORIES), study("so101_pair", "shared", TRAJECTORIES)]
    runs.append(study("so101_pair", "per-scheme", TRAJECTORIES))
    for r in runs:
        print(
            f"{r['robot']:11s} {r['mode']:10s} {r['trajectories']:3d} trajectories x {r['schemes']} schemes: "
            f"study {r['study_s']:.1f} s, command {r['command_s']:.1f} s ({r['workers']} workers), "
            f"{r['not_ok']} of {r['rows']} paths not ok"
        )
    floor = torque_floor()
    print(
        f"3003 schemes x {floor['samples']} samples: numpy solves {floor['batched_solve_s']:.3f} s, "
        f"minors {floor['minors_s']:.3f} s ({floor['batched_solve_s'] / floor['minors_s']:.1f}x faster)"
    )
    if not QUICK:
        print(f"goal: baxter shared 300 trajectories in <= 120 s: {runs[0]['command_s']:.1f} s")
        print(f"goal: so101_pair per-scheme 300 trajectories in <= 30 s: {runs[2]['command_s']:.1f} s")
    write("pair_study", {"quick": QUICK, "runs": runs, "torque_floor": floor})


if __name__ == "__main__":
    main()
