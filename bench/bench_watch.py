"""How soon ``nao-coop watch`` shows joint_states (issue 25 saw "joint_states (none yet)" for
about 3 s). A real-time demo run (exact engine, no scene) with two watches beside it, each a
process of its own as a user's would be: one started before the suite, one once the loop runs.
Wall times, from the arrivals each watch noted and the bag's first joint_states stamp:

- ``startup_gap_s``: the early watch's actuation_scheme (latched, from the scheme manager, up
  first) to its first joint_states: the suite's start-up, during which the driver waits for
  every node to listen;
- ``status_before_state_s``: its first controller/status to its first joint_states (a status
  before any state says "no reference for this time");
- ``delivery_s``: the first joint_states' stamp (the driver's wall clock) to its arrival at the
  early watch;
- ``late_watch_first_s``: the late watch's start to its first joint_states (discovery).

    python bench/bench_watch.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import io
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

from common import write

ROOT = pathlib.Path(__file__).resolve().parent.parent


def child(duration: float) -> None:
    """A watch for ``duration`` s; prints its start and each topic's first arrival (wall time) as JSON."""
    from nao_coop_dynamics.tools.watch import WatchState, watch

    class Arrivals(WatchState):
        def __init__(self):
            super().__init__()
            self.first: dict[str, float] = {}

        def note(self, topic, message, now):
            self.first.setdefault(topic, time.time())
            super().note(topic, message, now)

    state, start = Arrivals(), time.time()
    watch(duration, 0.25, True, io.StringIO(), state)
    print(json.dumps({"start": start, "first": state.first}))


def start_watch(duration: float) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, __file__, "--child", str(duration)], stdout=subprocess.PIPE, text=True, env=os.environ
    )


def one_run() -> dict:
    from nao_coop_dynamics.bags.reader import read_messages
    from nao_coop_dynamics.cli.demo import run_demo, run_paths

    watches = [start_watch(30.0)]

    def on_phase(phase: str, _pids) -> None:
        if phase == "running":
            watches.append(start_watch(6.0))

    with tempfile.TemporaryDirectory() as work:
        out = pathlib.Path(work) / "run"
        run_demo(ROOT, seconds_before_switch=2.0, total=8.0, out=out, engine="exact", scene=False, watch=on_phase)
        state = next(m for topic, _, m in read_messages(run_paths(out)["bag"]) if topic == "/joint_states")
    early, late = (json.loads(w.communicate()[0]) for w in watches)
    stamp = state.header.stamp.sec + state.header.stamp.nanosec * 1e-9
    first = early["first"]
    return {
        "startup_gap_s": first["joint_states"] - first["actuation_scheme"],
        "status_before_state_s": first["joint_states"] - first["controller/status"],
        "delivery_s": first["joint_states"] - stamp,
        "late_watch_first_s": late["first"]["joint_states"] - late["start"],
        "late_watch_first_scheme_s": late["first"]["actuation_scheme"] - late["start"],
        "late_watch_first_status_s": late["first"]["controller/status"] - late["start"],
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--child", type=float, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child is not None:
        child(args.child)
        return 0
    os.environ.setdefault("ROS_DOMAIN_ID", "83")
    runs = [one_run() for _ in range(args.repeat)]
    result = {"runs": runs, "median": {k: statistics.median(r[k] for r in runs) for k in runs[0]}}
    for key, value in result["median"].items():
        print(f"{key}: median {value:.3f} s over {len(runs)} runs ({', '.join(f'{r[key]:.3f}' for r in runs)})")
    print(f"wrote {write('watch', result)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
