"""Real-time loop figures from recorded bags: the suite at a given rate, real time, recorded,
then read back. At 100 Hz (NAO's control rate): the share of control cycles whose command
is out before the next step (goal >= 99.9 %); the highest rate sustained with >= 99 % on time
(goal >= 500 Hz); joint_states -> command latency p50 and p99 from the stamps the command
carries (goal p99 <= 2 ms).

    python bench/bench_loop.py [--seconds 6] [--rates 100 200 500 1000]
"""

from __future__ import annotations

import argparse
import os
import pathlib
import shutil
import tempfile

from common import write


def run_at(rate: float, seconds: float, root: pathlib.Path) -> dict:
    from dataclasses import asdict

    from nao_coop_dynamics.bags.analysis import summarize
    from nao_coop_dynamics.bags.reader import read_messages
    from nao_coop_dynamics.cli.demo import run_demo

    work = pathlib.Path(tempfile.mkdtemp(prefix="nao_coop_loop_"))
    params = work / "rate.yaml"
    params.write_text(
        f"/**/sim_driver:\n  ros__parameters:\n    rate: {rate}\n"
        f"/**/kinematics:\n  ros__parameters:\n    rate: {rate}\n"
    )
    os.environ["NAO_COOP_EXTRA_PARAMS"] = str(params)
    try:
        run_demo(root, seconds_before_switch=seconds / 2, total=seconds, out=work / "bag")
        run = summarize(list(read_messages(work / "bag")), rate_hz=rate)
    finally:
        os.environ.pop("NAO_COOP_EXTRA_PARAMS", None)
        shutil.rmtree(work, ignore_errors=True)
    return {
        "rate_hz": rate,
        **{
            k: v
            for k, v in asdict(run).items()
            if k in ("loop_rate_hz", "commands", "on_time_share", "latency_p50_ms", "latency_p99_ms", "joint_states")
        },
    }


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--seconds", type=float, default=6.0)
    parser.add_argument("--rates", type=float, nargs="+", default=[100.0, 200.0, 500.0, 1000.0])
    args = parser.parse_args()
    root = pathlib.Path(__file__).resolve().parents[1]
    runs = [run_at(rate, args.seconds, root) for rate in args.rates]
    for r in runs:
        print(
            f"{r['rate_hz']:6.0f} Hz requested: {r['loop_rate_hz']:7.1f} Hz achieved, {r['commands']} commands, "
            f"{100 * r['on_time_share']:6.2f} % on time, latency p50 {r['latency_p50_ms']:.2f} ms, "
            f"p99 {r['latency_p99_ms']:.2f} ms"
        )
    sustained = [r["rate_hz"] for r in runs if r["on_time_share"] >= 0.99 and r["loop_rate_hz"] >= 0.98 * r["rate_hz"]]
    at_100 = next((r for r in runs if r["rate_hz"] == 100.0), None)
    result = {
        "runs": runs,
        "highest_rate_99_on_time_hz": max(sustained) if sustained else None,
        "goal_on_time_at_100hz": 0.999,
        "goal_highest_rate_hz": 500,
        "goal_p99_ms": 2.0,
        "on_time_at_100hz": at_100["on_time_share"] if at_100 else None,
    }
    print(f"highest rate with >= 99 % on time: {result['highest_rate_99_on_time_hz']} Hz (goal >= 500)")
    print(f"wrote {write('loop', result)}")


if __name__ == "__main__":
    main()
