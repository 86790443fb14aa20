"""The compiled kernel's hot paths, per call from Python, against floors measured in the
same run on the same model (issue 11's goal table). Medians of interleaved batches, so
that a kernel figure and its floor see the same machine load; the ratios are the figures
to quote on a shared machine.

- closure per sample, warm start, against computeJointJacobians + updateFramePlacements
  (goal <= 4x): per sample of a 200-sample path solved in one call (ClosureKernel.solve_path,
  how the kernel is used: once per path): THE closure's figure; one call per sample beside it
  carries the Python call's own cost (bench_closure.py measures the compiled closure against
  the Python reference instead, and has no floor);
- CLIDM per sample against rnea + computeJointJacobians (goal <= 3x): per sample of one
  inverse_path call, and one call per sample;
- direct dynamics, one evaluation, against aba + computeJointJacobians (goal <= 4x): the
  kernel's KKT inside the kernel (accelerations_path, per state) and per call, and Pinocchio's
  constraintDynamics and lcaba from Python, with their differences to the KKT (constraintDynamics
  is not compiled into the kernel: it cost a minute of build CPU for this comparison only);
- the controller's numerics per cycle, arrays in, torques out (goal <= 15 us);
- the same per sample inside one path (Kernel.evaluate_path / samples): the study's cost.

    python bench/bench_kernel.py
"""

from __future__ import annotations

import os
import statistics

import numpy as np
import pinocchio as pin
from common import timed, write

from nao_coop_dynamics.control.control import computed_torque
from nao_coop_dynamics.kernel import Kernel
from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.direct import ClosedChainDynamics
from nao_coop_dynamics.model.objects import random_object
from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.closure.sampling import random_grasp
from nao_coop_kinematics.model.config_io import load_robot_config
from nao_coop_kinematics.model.model import GRASP_FRAME, LEFT_HAND_JOINT, RIGHT_HAND_JOINT, build_model, with_grasp
from nao_coop_kinematics.planning.reference import quintic
from nao_coop_kinematics.schemes import parse_mask

ROUNDS, CALLS = 25, 200


def interleaved(functions: dict[str, callable]) -> dict[str, float]:
    """Median microseconds per call of each function, batches interleaved."""
    times = {name: [] for name in functions}
    for _ in range(ROUNDS):
        for name, function in functions.items():
            times[name] += [t / CALLS for t in timed(lambda f=function: [f() for _ in range(CALLS)], 1)]
    return {name: statistics.median(values) * 1e6 for name, values in times.items()}


def rigid_constraint(model: pin.Model):
    """(data, models, datas) of a 6-D rigid constraint frame 10 = frame 11 (joint 10's frame
    held to the grasp frame on joint 5), as the kernel builds it."""
    frame_11 = model.frames[model.getFrameId(GRASP_FRAME)]
    constraint = pin.RigidConstraintModel(
        pin.ContactType.CONTACT_6D,
        model,
        LEFT_HAND_JOINT,
        pin.SE3.Identity(),
        RIGHT_HAND_JOINT,
        frame_11.placement,
        pin.ReferenceFrame.LOCAL,
    )
    models = pin.StdVec_RigidConstraintModel()
    models.append(constraint)
    datas = pin.StdVec_RigidConstraintData()
    datas.append(constraint.createData())
    return model.createData(), models, datas


def constraint_dynamics(model: pin.Model, q, qd, tau):
    """Pinocchio's own closed-loop direct dynamics (constraintDynamics) on that constraint."""
    data, models, datas = rigid_constraint(model)
    pin.initConstraintDynamics(model, data, models, datas)
    settings = pin.ProximalSettings(1e-13, 1e-8, 20)  # as the kernel: to rounding of the KKT
    return lambda: pin.constraintDynamics(model, data, q, qd, tau, models, datas, settings)


def lcaba(model: pin.Model, q, qd, tau, mu: float):
    """Pinocchio's loop-constrained ABA (lcaba) on that constraint; mu is its regularization."""
    data, models, datas = rigid_constraint(model)
    pin.computeJointMinimalOrdering(model, data, models)
    settings = pin.ProximalSettings(1e-14, mu, 1)
    return lambda: pin.lcaba(model, data, q, qd, tau, models, datas, settings)


def main() -> None:
    config = load_robot_config()
    rng = np.random.default_rng(0)
    base = build_model(config)
    q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    model = with_grasp(base, q, random_object(base, q, (0.05, 0.5), (0.03, 0.15), rng))
    scheme = parse_mask("10100-10001")
    data = model.createData()
    kernel, chain = Kernel(model), ClosedChain(model)
    dynamics, direct = ClosedLoopDynamics(model), ClosedChainDynamics(model)
    qd, qdd, _ = dynamics.inverse_from_actuated(q, rng.normal(size=4), rng.normal(size=4), scheme)
    # a warm start as along a path: the next sample by the predictor, dt = 5 ms
    dt = 0.005
    q_next_act = q[scheme.actuated] + qd[scheme.actuated] * dt
    warm = q + qd * dt
    tau = np.zeros(10)
    tau[scheme.actuated] = rng.normal(size=4)
    q_ref, qd_ref, qdd_ref = q + 0.01, qd, qdd
    peak = config.peak_torque
    # a 200-sample path for the per-sample figures in one call: the study's quintic, 0.3 rad
    samples, t_final = 200, 2.0
    r, rd, rdd = quintic(np.linspace(0.0, t_final, samples), t_final)
    path_act = q[scheme.actuated] + np.outer(r, np.full(4, 0.3))
    path = kernel.solve_path(
        scheme, path_act, q, t_final / (samples - 1), np.outer(rd, np.full(4, 0.3)), np.outer(rdd, np.full(4, 0.3))
    )
    assert path.ok, "the benchmark's path must close"
    path_dt = t_final / (samples - 1)
    batch = 200
    states = np.repeat(q[None], batch, 0), np.repeat(qd[None], batch, 0), np.repeat(tau[None], batch, 0)

    def closure_floor():
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)

    def clidm_floor():
        pin.rnea(model, data, q, qd, qdd)
        pin.computeJointJacobians(model, data, q)

    def direct_floor():
        pin.aba(model, data, q, qd, tau)
        pin.computeJointJacobians(model, data, q)

    functions = {
        "closure_floor": closure_floor,
        "closure_kernel": lambda: kernel.solve_positions(scheme, q_next_act, warm),
        "closure_kernel_path": lambda: kernel.solve_path(scheme, path_act, q, path_dt),
        "closure_python": lambda: chain.solve_positions(scheme, q_next_act, warm),
        "clidm_floor": clidm_floor,
        "clidm_kernel": lambda: kernel.inverse(q, qd, qdd, scheme),
        "clidm_kernel_path": lambda: kernel.inverse_path(path.q, path.qd, path.qdd, scheme),
        "clidm_python": lambda: dynamics.inverse(q, qd, qdd, scheme),
        "direct_floor": direct_floor,
        "direct_kernel_kkt": lambda: kernel.accelerations(q, qd, tau),
        "direct_kernel_kkt_batch": lambda: kernel.accelerations_path(*states),
        "direct_python_kkt": lambda: direct.accelerations(q, qd, tau),
        "control_kernel": lambda: kernel.control_cycle(q, qd, q_ref, qd_ref, qdd_ref, scheme, 100.0, 20.0, peak),
        "control_python": lambda: computed_torque(dynamics, scheme, q, qd, q_ref, qd_ref, qdd_ref, 100.0, 20.0, peak),
    }
    exact_constraint_dynamics = None
    try:
        run = constraint_dynamics(model, q, qd, tau)
        exact_constraint_dynamics = float(np.abs(run() - direct.accelerations(q, qd, tau).qdd).max())
        functions["direct_pinocchio_constraint_dynamics"] = run
    except (AttributeError, TypeError, RuntimeError, ValueError) as error:
        print(f"constraintDynamics not measured: {error}")
    reference_qdd = direct.accelerations(q, qd, tau).qdd
    lcaba_difference = {}
    for mu in (1e-8, 1e-6, 1e-4):
        try:
            run = lcaba(model, q, qd, tau, mu)
            lcaba_difference[mu] = float(np.abs(run() - reference_qdd).max() / np.abs(reference_qdd).max())
            functions[f"direct_pinocchio_lcaba_mu_{mu:g}"] = run
        except (AttributeError, TypeError, RuntimeError, ValueError) as error:
            print(f"lcaba not measured: {error}")
            break
    us = interleaved(functions)
    # the one-call-per-path figures, per sample or state
    us["closure_kernel_path"] /= samples
    us["clidm_kernel_path"] /= samples
    us["direct_kernel_kkt_batch"] /= batch
    # the study's per-sample cost: one path of 200 samples in one call
    q_end = kernel.solve_positions(scheme, q[scheme.actuated] + 0.3, q).q
    path_args = (
        q,
        q_end,
        scheme,
        2.0,
        200,
        config.lower_mdh,
        config.upper_mdh,
        peak,
        config.nominal_torque,
        config.speed_limit,
    )
    path_us = statistics.median(timed(lambda: kernel.evaluate_path(*path_args), 40)) * 1e6 / 200

    result = {
        "load_average": os.getloadavg(),
        "cpus": os.cpu_count(),
        "us": us,
        "path_us_per_sample": path_us,
        "closure_ratio_to_floor": us["closure_kernel_path"] / us["closure_floor"],
        "closure_ratio_to_floor_one_call_per_sample": us["closure_kernel"] / us["closure_floor"],
        "closure_goal_ratio": 4.0,
        "clidm_ratio_to_floor": us["clidm_kernel_path"] / us["clidm_floor"],
        "clidm_ratio_to_floor_one_call_per_sample": us["clidm_kernel"] / us["clidm_floor"],
        "clidm_goal_ratio": 3.0,
        "direct_ratio_to_floor": us["direct_kernel_kkt_batch"] / us["direct_floor"],
        "direct_kkt_ratio_to_floor_one_call": us["direct_kernel_kkt"] / us["direct_floor"],
        "lcaba_relative_difference_to_kkt": {f"{mu:g}": d for mu, d in lcaba_difference.items()},
        "direct_goal_ratio": 4.0,
        "control_us": us["control_kernel"],
        "control_goal_us": 15.0,
        "constraint_dynamics_max_difference_to_kkt": exact_constraint_dynamics,
    }
    print(f"load average {result['load_average'][0]:.1f} on {os.cpu_count()} cores (ratios are the figures)")
    print(
        f"closure per sample: kernel {us['closure_kernel_path']:.2f} us in a {samples}-sample path call, "
        f"{us['closure_kernel']:.1f} us one call per sample, Python {us['closure_python']:.1f} us; floor "
        f"{us['closure_floor']:.2f} us; ratio {result['closure_ratio_to_floor']:.1f} in a path "
        f"({result['closure_ratio_to_floor_one_call_per_sample']:.1f} one call per sample) (goal <= 4)"
    )
    print(
        f"CLIDM per sample: kernel {us['clidm_kernel_path']:.2f} us in a path call, {us['clidm_kernel']:.1f} us "
        f"one call per sample, Python {us['clidm_python']:.1f} us; floor {us['clidm_floor']:.2f} us; ratio "
        f"{result['clidm_ratio_to_floor']:.1f} in a path ({result['clidm_ratio_to_floor_one_call_per_sample']:.1f}"
        f" one call per sample) (goal <= 3)"
    )
    print(
        f"direct dynamics per evaluation, inside the kernel: KKT {us['direct_kernel_kkt_batch']:.2f} us (the "
        f"integrator's); one call from "
        f"Python: kernel KKT {us['direct_kernel_kkt']:.1f} us, Python KKT {us['direct_python_kkt']:.1f} us; floor "
        f"(aba + computeJointJacobians) {us['direct_floor']:.2f} us; ratio {result['direct_ratio_to_floor']:.1f} "
        f"(goal <= 4)"
    )
    if "direct_pinocchio_constraint_dynamics" in us:
        print(
            f"  pin.constraintDynamics from Python {us['direct_pinocchio_constraint_dynamics']:.1f} us "
            f"(max |qdd - KKT| {exact_constraint_dynamics:.1e})"
        )
    for mu, difference in lcaba_difference.items():
        print(
            f"  pin.lcaba mu {mu:g} from Python {us[f'direct_pinocchio_lcaba_mu_{mu:g}']:.1f} us, "
            f"|qdd - KKT| / |qdd| {difference:.1e} (a regularized one-pass solve: not exact)"
        )
    print(
        f"controller numerics per cycle: kernel {us['control_kernel']:.1f} us, Python {us['control_python']:.1f} us"
        f" (goal <= 15 us)"
    )
    print(f"study path: {path_us:.1f} us per sample (closure + rates + CLIDM + eta, 200 samples in one call)")
    print(f"wrote {write('kernel', result)}")


if __name__ == "__main__":
    main()
