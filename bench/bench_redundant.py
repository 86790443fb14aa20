"""Redundant actuation: the generalized CLIDM with bounds per sample against today's CLIDM
(goal <= 10x), and the ``--actuated 5`` study against the minimal study on the same
trajectories (goal within 3x). Both measured in the same run, interleaved where cheap.

    python bench/bench_redundant.py [--trajectories N] [--workers W] [--squeeze S] [--skip-study]

Also the controller's cycle (``controller_cycle``): the compiled 4-motor cycle the node runs
(Kernel.control_cycle), the same law in Python (redundant_control.redundant_torque, k = 4), and
redundant_torque for 5 motors (least power, and with a squeeze target) and for 10 (squeeze), at
the suite's grasp, on the same machine load (interleaved), as ratios to the compiled cycle.

The minimal reference runs the same 139 admissible 4-joint schemes the redundant study
walks (``--schemes all``), and also the paper's 71 (``--schemes admissible``).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
from common import timed, write

from nao_coop_dynamics.control.redundant_control import redundant_torque
from nao_coop_dynamics.kernel import Kernel
from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.internal_wrench import squeeze_wrench
from nao_coop_dynamics.model.objects import random_object
from nao_coop_dynamics.model.redundant import DistributionSettings, RedundantDynamics
from nao_coop_dynamics.model.suite import suite_dynamics, suite_redundant_dynamics
from nao_coop_dynamics.study.redundant_study import RedundantStudySettings, run_redundant_study
from nao_coop_dynamics.study.study import StudySettings, run_study
from nao_coop_dynamics.study.study_config import load_study_config
from nao_coop_kinematics.actuation import ActuatedSet, parse_actuated
from nao_coop_kinematics.closure.sampling import random_grasp
from nao_coop_kinematics.model.config_io import load_robot_config, load_table2
from nao_coop_kinematics.model.model import build_model, with_grasp
from nao_coop_kinematics.runtime.params_file import load_suite_object
from nao_coop_kinematics.schemes import SchemeTable, parse_mask


def per_sample(config) -> dict:
    rng = np.random.default_rng(0)
    base = build_model(config)
    q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    grasped = random_object(base, q, (0.05, 0.5), (0.03, 0.15), rng)
    model = with_grasp(base, q, grasped)
    minimal = ClosedLoopDynamics(model)
    scheme = parse_mask("10100-10001")
    qd, qdd, _ = minimal.inverse_from_actuated(q, rng.normal(size=4), rng.normal(size=4), scheme)
    redundant = RedundantDynamics(model, grasped)
    five = ActuatedSet((0, 1, 2, 5, 9))
    bounded = DistributionSettings(peak=config.peak_torque)
    # bounds that bind but can be met (another solution fits them): the QP runs every call
    result = redundant.inverse(q, qd, qdd, five)
    tau = result.tau[five.actuated]
    null = np.linalg.svd(result.basis[five.actuated].T)[2][4:].T
    tight = np.array(config.peak_torque, dtype=float)
    tight[five.actuated] = np.abs(tau + null @ np.array([0.3 * np.abs(tau).max()])) * 1.01
    binding = DistributionSettings(peak=tight)
    statuses = {
        "bounded": redundant.inverse(q, qd, qdd, five, bounded).distribution,
        "binding": redundant.inverse(q, qd, qdd, five, binding).distribution,
    }
    times = {"minimal": [], "bounded": [], "binding": []}
    for _ in range(20):  # interleaved: the same machine load for all
        times["minimal"] += timed(lambda: minimal.inverse(q, qd, qdd, scheme), 100)
        times["bounded"] += timed(lambda: redundant.inverse(q, qd, qdd, five, bounded), 100)
        times["binding"] += timed(lambda: redundant.inverse(q, qd, qdd, five, binding), 20)
    us = {name: statistics.median(values) * 1e6 for name, values in times.items()}
    return {
        "minimal_us": us["minimal"],
        "redundant_bounded_us": us["bounded"],
        "redundant_binding_us": us["binding"],
        "ratio_bounded": us["bounded"] / us["minimal"],
        "ratio_binding": us["binding"] / us["minimal"],
        "statuses": statuses,
        "goal_ratio": 10.0,
    }


def controller_cycle(config, squeeze: float) -> dict:
    """The controller's cycle per number of motors (microseconds, medians of interleaved runs)."""
    shared = load_suite_object()  # config/suite.yaml, the nodes' defaults where it says nothing
    grasp, mass, sides = shared.grasp_nao, shared.mass, shared.sides
    minimal = suite_dynamics(config, grasp, mass, sides, True)
    redundant = suite_redundant_dynamics(config, grasp, mass, sides, minimal)
    kernel = Kernel(minimal.model)
    rng = np.random.default_rng(1)
    q = config.from_nao(np.asarray(grasp, float))
    scheme = parse_mask("10100-10001")
    qd = minimal.chain.velocities(q, scheme, 0.1 * rng.normal(size=4))
    reference = (q + 0.01 * rng.normal(size=10), qd + 0.05 * rng.normal(size=10), rng.normal(size=10))
    peak = config.peak_torque
    target = squeeze_wrench(redundant.model, squeeze)
    five, ten = parse_actuated("10110-10001"), ActuatedSet(tuple(range(10)))
    cases = {
        "k4_compiled": lambda: kernel.control_cycle(q, qd, *reference, scheme, 400.0, 40.0, peak),
        "k4_python": lambda: redundant_torque(redundant, scheme, q, qd, *reference, 400.0, 40.0, peak),
        "k5_least_power": lambda: redundant_torque(redundant, five, q, qd, *reference, 400.0, 40.0, peak),
        "k5_squeeze": lambda: redundant_torque(redundant, five, q, qd, *reference, 400.0, 40.0, peak, None, target),
        "k10_squeeze": lambda: redundant_torque(redundant, ten, q, qd, *reference, 400.0, 40.0, peak, None, target),
    }
    statuses = {name: getattr(case(), "qp_status", "not_used") for name, case in cases.items()}
    times = {name: [] for name in cases}
    for _ in range(20):  # interleaved: the same machine load for all
        for name, case in cases.items():
            times[name] += timed(case, 50)
    us = {name: statistics.median(values) * 1e6 for name, values in times.items()}
    return {
        "us": us,
        "ratio_to_compiled_k4": {name: us[name] / us["k4_compiled"] for name in cases},
        "qp_status": statuses,
        "squeeze": squeeze,
    }


def studies(config, trajectories: int, workers: int, squeeze: float) -> dict:
    study = load_study_config()
    table = SchemeTable(load_table2())
    walls, cpus = {}, {}

    def measure(name, function):
        start, cpu = time.perf_counter(), time.process_time()
        function()
        walls[name], cpus[name] = time.perf_counter() - start, time.process_time() - cpu

    for which in ("all", "admissible"):
        settings = StudySettings(
            trajectories=trajectories,
            seed=0,
            schemes=which,
            samples=study.samples,
            t_final=study.t_final,
            workers=workers,
        )
        measure(f"minimal_{which}", lambda: run_study(config, study, table, settings))
    for name, value in (("redundant_k5", squeeze), ("redundant_k5_no_squeeze", 0.0)):
        redundant = RedundantStudySettings(
            trajectories=trajectories,
            seed=0,
            actuated=5,
            samples=study.samples,
            t_final=study.t_final,
            workers=workers,
            squeeze=value,
        )
        measure(name, lambda: run_redundant_study(config, study, redundant))
    # with one worker the process's CPU time is the work, whatever the machine's load
    use = cpus if workers == 1 else walls
    return {
        "wall_s": walls,
        "cpu_s": cpus if workers == 1 else None,
        "trajectories": trajectories,
        "workers": workers,
        "squeeze": squeeze,
        "ratios_from": "cpu" if workers == 1 else "wall",
        "ratio_to_minimal_all": use["redundant_k5"] / use["minimal_all"],
        "ratio_to_minimal_admissible": use["redundant_k5"] / use["minimal_admissible"],
        "ratio_no_squeeze_to_minimal_all": use["redundant_k5_no_squeeze"] / use["minimal_all"],
        "goal_ratio": 3.0,
    }


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--trajectories", type=int, default=300)
    parser.add_argument("--skip-study", action="store_true", help="the per-sample figures only")
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--squeeze", type=float, default=2.0)
    args = parser.parse_args()
    config = load_robot_config()
    sample = per_sample(config)
    print(
        f"per sample: minimal CLIDM {sample['minimal_us']:.1f} us; 5 motors with bounds "
        f"{sample['redundant_bounded_us']:.1f} us (ratio {sample['ratio_bounded']:.1f}, goal <= 10), with binding "
        f"bounds (QP) {sample['redundant_binding_us']:.1f} us (ratio {sample['ratio_binding']:.1f})"
    )
    cycle = controller_cycle(config, args.squeeze)
    print(
        "controller cycle: "
        + ", ".join(
            f"{name} {cycle['us'][name]:.0f} us "
            f"({cycle['ratio_to_compiled_k4'][name]:.1f}x, {cycle['qp_status'][name]})"
            for name in cycle["us"]
        )
    )
    if args.skip_study:
        print(f"wrote {write('redundant', {'per_sample': sample, 'controller_cycle': cycle})}")
        return
    study = studies(config, args.trajectories, args.workers, args.squeeze)
    used = study["cpu_s"] or study["wall_s"]
    print(
        f"study, {args.trajectories} trajectories, {args.workers} worker(s), {study['ratios_from']} seconds: "
        f"minimal 139 schemes {used['minimal_all']:.1f}, minimal 71 {used['minimal_admissible']:.1f}, "
        f"--actuated 5 with squeeze {args.squeeze:g} N {used['redundant_k5']:.1f}, without "
        f"{used['redundant_k5_no_squeeze']:.1f}: ratio {study['ratio_to_minimal_all']:.2f} to the same 139 paths "
        f"({study['ratio_no_squeeze_to_minimal_all']:.2f} without squeeze), "
        f"{study['ratio_to_minimal_admissible']:.2f} to the 71 (goal <= 3)"
    )
    print(f"wrote {write('redundant', {'per_sample': sample, 'controller_cycle': cycle, 'study': study})}")


if __name__ == "__main__":
    main()
