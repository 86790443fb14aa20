"""The automatic mode's choice for a described pair over all its admissible schemes
(control/pair_auto_choice.py), on a reference of 10 closed samples ahead and of 200 (what the
scheme manager buffers: the ranking on 10 of them, the schemes tried judged on all), against
the scheme-by-scheme way (PairDynamics.inverse per scheme and sample, as control/switching.py
predicts NAO's) on the 10, measured in the same run. Issue 25's goal: <= 50 ms for baxter's 3003.

    python bench/bench_pair_auto_choice.py
"""

from __future__ import annotations

import os
import statistics

from common import timed, write

from nao_coop_dynamics.control.pair_auto_choice import PairAutoChoice
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_dynamics.study.pair_study import PairStudySettings, shared_motion
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.closure.pair_closure import closed_initial
from nao_coop_kinematics.model.arm_pair import build_arm_pair, peak_torques
from nao_coop_kinematics.model.robot_description import load_description

ROBOTS = ["so101_pair", "baxter"]
SAMPLES = 10
BUFFERED = 200


def measure(name: str) -> dict:
    pair = closed_initial(build_arm_pair(load_description(name)))
    admissible = [v.actuated for v in pair_census(pair).admissible]
    settings = PairStudySettings(trajectories=1, seed=1, mode="shared", samples=BUFFERED)
    motion = shared_motion(pair, admissible, 0, settings)
    path = motion.path
    buffered = [(path.t[k], path.q[k], path.qd[k], path.qdd[k]) for k in range(len(path.t))]
    reference = buffered[:: BUFFERED // SAMPLES][:SAMPLES]
    dynamics = PairDynamics(pair, motion.case.model)
    chooser = PairAutoChoice(dynamics, admissible, peak_torques(pair))
    current = motion.case.end_scheme
    choice = chooser.choose(current, reference, 0.05, 0.1)
    batched = statistics.median(timed(lambda: chooser.choose(current, reference, 0.05, 0.1), 15))
    long = statistics.median(timed(lambda: chooser.choose(current, buffered, 0.05, 0.1), 7))
    some = admissible[:: max(1, len(admissible) // 40)]  # the scheme-by-scheme way, on a share, scaled

    def one_by_one():
        for scheme in some:
            for _, q, qd, qdd in reference:
                dynamics.inverse(q, qd, qdd, scheme)

    loop = statistics.median(timed(one_by_one, 3)) * len(admissible) / len(some)
    return {
        "robot": name,
        "schemes": len(admissible),
        "samples": len(reference),
        "choice_s": batched,
        "buffered_samples": len(buffered),
        "choice_buffered_s": long,
        "scheme_by_scheme_s": loop,
        "speedup": loop / batched,
        "tried": choice.tried,
        "chosen": list(choice.scheme) if choice.scheme is not None else None,
    }


def main() -> None:
    runs = [measure(name) for name in ROBOTS]
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    for r in runs:
        print(
            f"{r['robot']}: the choice among {r['schemes']} schemes over {r['samples']} samples in "
            f"{1e3 * r['choice_s']:.1f} ms (goal <= 50 ms for baxter), scheme by scheme "
            f"{1e3 * r['scheme_by_scheme_s']:.0f} ms: {r['speedup']:.0f}x; {r['tried']} tried; over "
            f"{r['buffered_samples']} samples: {1e3 * r['choice_buffered_s']:.1f} ms"
        )
    print(f"wrote {write('pair_auto_choice', {'runs': runs})}")


if __name__ == "__main__":
    main()
