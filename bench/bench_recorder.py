"""What a kill -9 of the recorder loses, and what the recorder costs, for two chunk flush
periods (issue 26: <= 100 ms lost at the new CPU budget; 465 ms was measured at 0.5 s). Real
time at 100 Hz, the loop running (kinematics, controller, sim driver) and the recorder on its
topics; per flush period: the recorder's CPU per 10 ms cycle over WINDOW seconds (utime + stime),
then KILLS kill -9s, each bag repaired and read back, the loss the time from its last message
to the kill.

    python bench/bench_recorder.py [--window 60] [--kills 4]
"""

from __future__ import annotations

import argparse
import pathlib
import random
import shutil
import signal
import tempfile
import time

from bench_faults import wait
from common import write
from processes import TICK, Processes, cpu_seconds

FLUSH_PERIODS = (0.5, 0.05)


def lost(work: pathlib.Path, bag: pathlib.Path, killed_ns: int) -> float:
    from nao_coop_dynamics.bags.reader import iter_raw, verify
    from nao_coop_dynamics.bags.repair import repair

    repair(bag)
    last = max(t for _, _, t, _ in iter_raw(verify(bag).mcap))
    return (killed_ns - last) * 1e-9


def one_period(work: pathlib.Path, flush: float, window: float, kills: int, rng: random.Random) -> dict:
    import rclpy
    from rclpy.node import Node

    from nao_coop_msgs.msg import ControllerStatus

    suite = Processes(work)
    rclpy.init()
    probe = Node("recorder_bench_probe")
    status: list = []
    probe.create_subscription(ControllerStatus, "controller/status", lambda m: status.append(m), 100)
    losses, cpu = [], None
    try:
        suite.start("kinematics")
        suite.start("controller")
        suite.start("sim_driver", "start_subscribers:=2")  # the kinematics node and the controller
        wait(probe, lambda: sum(not m.stale_input for m in status) > 100, 90, "the loop under control")
        for k in range(kills):
            label, bag = f"recorder_{k}", work / f"bag_{k}"
            process = suite.start("recorder", f"output:={bag}", f"flush_period:={flush}", label=label)
            # chunks flushed with messages: the recording is under way (its start-up is not measured)
            wait(probe, lambda: sum(f.stat().st_size for f in bag.glob("*.mcap")) > 50_000, 60, "a recording")
            if k == 0:  # the CPU window on the first recording
                start_cpu, start = cpu_seconds(process.pid), time.monotonic()
                time.sleep(window)
                cycles = (time.monotonic() - start) * 100.0
                cpu = 1e6 * (cpu_seconds(process.pid) - start_cpu) / cycles
            else:
                time.sleep(rng.uniform(0.0, 1.0))  # a kill at any phase of the flush period
            killed = time.time_ns()
            suite.stop(label, signal.SIGKILL)
            losses.append(lost(work, bag, killed))
    finally:
        for label in list(suite.running):
            suite.stop(label)
        probe.destroy_node()
        rclpy.try_shutdown()
    return {
        "flush_period_s": flush,
        "recorder_cpu_us_per_cycle": cpu,
        "cpu_resolution_us_per_cycle": 1e6 / TICK / (window * 100.0),
        "lost_s": losses,
        "lost_max_s": max(losses),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--window", type=float, default=60.0, help="CPU window [s] (default 60)")
    parser.add_argument("--kills", type=int, default=4, help="kill -9s per flush period (default 4)")
    args = parser.parse_args()
    rng = random.Random(0)
    runs = []
    for flush in FLUSH_PERIODS:
        work = pathlib.Path(tempfile.mkdtemp(prefix="bench_recorder_"))
        try:
            runs.append(one_period(work, flush, args.window, args.kills, rng))
        finally:
            shutil.rmtree(work, ignore_errors=True)
    for r in runs:
        losses = ", ".join(f"{1e3 * x:.0f}" for x in r["lost_s"])
        print(
            f"flush every {r['flush_period_s']:g} s: the recorder {r['recorder_cpu_us_per_cycle']:.0f} us of CPU per "
            f"10 ms cycle (resolution {r['cpu_resolution_us_per_cycle']:.0f} us); a kill -9 lost {losses} ms "
            f"(goal <= 100 ms)"
        )
    print(f"wrote {write('recorder', {'window_s': args.window, 'runs': runs})}")


if __name__ == "__main__":
    main()
