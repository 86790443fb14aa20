"""Tracking on MuJoCo for every shipped pair with study draws: a study path within the peak
torques (study/pair_study.motion_within_peaks) at 100 Hz, the suite's gains, the plant built from
the URDF (sim/mujoco/pair_plant.py), with and without the URDF's joint losses and the law's
friction feed-forward (control/pair_computed_torque.py). Issue 25's figure: <= 5 mrad rms.

    python bench/bench_pair_tracking.py
"""

from __future__ import annotations

import time

from common import write

from nao_coop_dynamics.control.pair_computed_torque import PairComputedTorque, joint_friction
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_dynamics.sim.mujoco.mujoco_io import load_mujoco_settings
from nao_coop_dynamics.sim.mujoco.pair_plant import PairMujocoPlant
from nao_coop_dynamics.sim.pair_tracking import track
from nao_coop_dynamics.study.pair_study import motion_within_peaks
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.closure.pair_closure import PairClosure, closed_initial
from nao_coop_kinematics.model.arm_pair import build_arm_pair, peak_torques
from nao_coop_kinematics.model.robot_description import load_description

ROBOTS = ["so101_pair", "ur5_pair", "baxter", "g1", "talos"]
RATE, KP, KD = 100.0, 400.0, 40.0
KI = 2000.0  # [1/s^3] under kp kd = 16000, the bound of a stable PID on a double integrator
CASES = [
    ("no losses", False, False, 0.0),
    ("URDF losses", True, False, 0.0),
    ("URDF losses + feed-forward", True, True, 0.0),
    ("URDF losses + feed-forward + integral", True, True, KI),
]


def measure(name: str) -> list[dict]:
    pair = closed_initial(build_arm_pair(load_description(name)))
    motion = motion_within_peaks(pair, [v.actuated for v in pair_census(pair).admissible], RATE)
    if motion is None:
        return [{"robot": name, "case": "none", "error": "no study path within the peak torques"}]
    model, path, scheme = motion.case.model, motion.path, motion.case.end_scheme
    friction = joint_friction(pair)
    out = []
    for label, losses, feed_forward, ki in CASES:
        plant = PairMujocoPlant(pair, model, scheme, load_mujoco_settings(), losses)
        law = PairComputedTorque(
            PairDynamics(pair, model),
            PairClosure(pair, model),
            KP,
            KD,
            peak_torques(pair),
            len(scheme),
            friction if feed_forward else None,
            ki,
        )
        start = time.perf_counter()
        result = track(plant, law, scheme, path.t, path.q, path.qd, path.qdd)
        out.append(
            {
                "robot": name,
                "case": label,
                "viscous": float(friction[0].max()),
                "dry": float(friction[1].max()),
                "rms_mrad": 1e3 * result.rms,
                "max_mrad": 1e3 * result.max,
                "residual": result.residual,
                "saturated": result.saturated,
                "periods": result.periods,
                "wall_s": time.perf_counter() - start,
            }
        )
    return out


def main() -> None:
    runs = [row for name in ROBOTS for row in measure(name)]
    print(f"{'robot':12s} {'case':38s} {'rms':>9s} {'max':>9s} {'residual':>9s}  (mrad, m/rad; at {RATE:g} Hz)")
    for r in runs:
        if "error" in r:
            print(f"{r['robot']:12s} {r['error']}")
            continue
        print(f"{r['robot']:12s} {r['case']:38s} {r['rms_mrad']:9.2f} {r['max_mrad']:9.2f} {r['residual']:9.1e}")
    print(f"wrote {write('pair_tracking', {'rate_hz': RATE, 'kp': KP, 'kd': KD, 'ki': KI, 'runs': runs})}")


if __name__ == "__main__":
    main()
