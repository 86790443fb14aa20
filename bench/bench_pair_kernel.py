"""The compiled kernel of any described pair (nao_coop_native.PairPath) per sample, against
Pinocchio's floors measured in the same run on the same model (medians of interleaved batches,
as bench_kernel.py does for NAO; the floors are called from Python, as there):

- the CLIDM alone (``inverse_path`` over a 200-sample closed path) against rnea +
  computeJointJacobians: issue 24's goal for 14 joints is <= 2x (NAO's bench_kernel: 1.6x);
- the whole study path per sample (closure, rates, accelerations, CLIDM, eta) against the
  Pinocchio calls it cannot do without: two computeJointJacobians (the Newton step and the
  check at the solution), the second-order forward pass of the drift and the rnea;
- the controller's cycle (control/pair_computed_torque.py with the friction fed forward and an
  integral): the readable law against the compiled one (``compiled=True``), both as the node
  calls them, against computeJointJacobians + forwardKinematics (second order) + rnea, the
  Pinocchio calls a cycle cannot do without. Issue 25's goal on Baxter: the controller's whole
  cycle in-process <= 80 us, of which these numerics are a part.

    python bench/bench_pair_kernel.py [--quick]
"""

from __future__ import annotations

import os
import statistics
import sys

import numpy as np
import pinocchio as pin
from common import timed, write

from nao_coop_dynamics.control.pair_computed_torque import PairComputedTorque, joint_friction
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_dynamics.study.pair_path_kernel import PairPathKernel
from nao_coop_dynamics.study.pair_trajectory import pair_case
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.closure.pair_closure import PairClosure, closed_initial
from nao_coop_kinematics.model.arm_pair import build_arm_pair, peak_torques
from nao_coop_kinematics.model.robot_description import load_description

QUICK = "--quick" in sys.argv
ROBOTS = ["so101_pair", "baxter", "g1"]
ROUNDS, CALLS, SAMPLES = (5, 20, 200) if QUICK else (25, 100, 200)


def interleaved(functions: dict) -> dict[str, float]:
    """Median microseconds per call of each function, batches interleaved."""
    times = {name: [] for name in functions}
    for _ in range(ROUNDS):
        for name, function in functions.items():
            times[name] += [t / CALLS for t in timed(lambda f=function: [f() for _ in range(CALLS)], 1)]
    return {name: statistics.median(values) * 1e6 for name, values in times.items()}


def measure(name: str) -> dict:
    pair = closed_initial(build_arm_pair(load_description(name)))
    admissible = [v.actuated for v in pair_census(pair).admissible]
    draws = pair.description.study
    case = pair_case(pair, admissible, draws, np.random.default_rng(3))
    kernel = PairPathKernel(pair, case, peak_torques(pair))
    path, _ = kernel.evaluate(case.end_scheme, draws.t_final, SAMPLES, keep_samples=True)
    assert path.status == "ok", "the benchmark's path must close"
    model, data = case.model, case.model.createData()
    k = SAMPLES // 2
    q, v, a = pair.to_pinocchio(path.q[k]), np.zeros(model.nv), np.zeros(model.nv)
    v[pair.v_index], a[pair.v_index] = path.qd[k], path.qdd[k]
    zero = np.zeros(model.nv)
    scheme = list(case.end_scheme)

    def clidm_floor():
        pin.rnea(model, data, q, v, a)
        pin.computeJointJacobians(model, data, q)

    def path_floor():
        pin.computeJointJacobians(model, data, q)
        pin.computeJointJacobians(model, data, q)
        pin.forwardKinematics(model, data, q, v, zero)
        pin.rnea(model, data, q, v, a)

    def cycle_floor():
        pin.computeJointJacobians(model, data, q)
        pin.forwardKinematics(model, data, q, v, zero)
        pin.rnea(model, data, q, v, a)

    law_args = (PairDynamics(pair, model), PairClosure(pair, model), 400.0, 40.0, peak_torques(pair), len(scheme))
    friction = joint_friction(pair)
    reference = PairComputedTorque(*law_args, friction, ki=100.0)
    compiled = PairComputedTorque(*law_args, friction, ki=100.0, compiled=True)
    q_ref, qd_ref, qdd_ref = path.q[k + 1], path.qd[k + 1], path.qdd[k + 1]
    measured = (path.q[k], path.qd[k])
    cycle = lambda law: law.command(case.end_scheme, *measured, q_ref, qd_ref, qdd_ref, 0.01)  # noqa: E731

    us = interleaved(
        {
            "cycle_floor": cycle_floor,
            "cycle_reference": lambda: cycle(reference),
            "cycle_compiled": lambda: cycle(compiled),
            "clidm_floor": clidm_floor,
            "clidm_kernel_path": lambda: kernel.native.inverse_path(path.q, path.qd, path.qdd, scheme),
            "path_floor": path_floor,
            "path_kernel": lambda: kernel.evaluate(case.end_scheme, draws.t_final, SAMPLES),
        }
    )
    us["clidm_kernel_path"] /= SAMPLES
    us["path_kernel"] /= SAMPLES
    return {
        "robot": name,
        "joints": pair.n,
        "mobility": len(case.end_scheme),
        "us": us,
        "clidm_ratio_to_floor": us["clidm_kernel_path"] / us["clidm_floor"],
        "path_ratio_to_floor": us["path_kernel"] / us["path_floor"],
        "cycle_ratio_to_floor": us["cycle_compiled"] / us["cycle_floor"],
        "cycle_speedup": us["cycle_reference"] / us["cycle_compiled"],
    }


def main() -> None:
    runs = [measure(name) for name in ROBOTS]
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores (the ratios are the figures)")
    for r in runs:
        us = r["us"]
        print(
            f"{r['robot']} ({r['joints']} joints): CLIDM {us['clidm_kernel_path']:.2f} us per sample in a path call, "
            f"floor (rnea + computeJointJacobians) {us['clidm_floor']:.2f} us: {r['clidm_ratio_to_floor']:.2f}x "
            f"(goal for 14 joints <= 2x); study path {us['path_kernel']:.2f} us per sample, floor "
            f"{us['path_floor']:.2f} us: {r['path_ratio_to_floor']:.2f}x"
        )
        print(
            f"    control cycle: compiled {us['cycle_compiled']:.1f} us, readable {us['cycle_reference']:.1f} us "
            f"({r['cycle_speedup']:.1f}x); floor {us['cycle_floor']:.1f} us: {r['cycle_ratio_to_floor']:.2f}x"
        )
    print(f"wrote {write('pair_kernel', {'quick': QUICK, 'load_average': os.getloadavg(), 'runs': runs})}")


if __name__ == "__main__":
    main()
