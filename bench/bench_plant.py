"""Robustness on the MuJoCo plant, and its step cost.

The demo trajectory (config/suite.yaml) tracked in lock-step by the computed-torque controller
on the MuJoCo plant, for a few schemes (Table 2 no. 4 and 41 of the demo, 56 with the lowest
predicted eta on this path, 12 with the largest distance to a singularity on it), sweeping the
object-mass error of the plant (-50 % .. +50 %: the controller is told the nominal mass) and
the gains kp/kd (critically damped, kd = 2 sqrt(kp)). Also: the nominal case on the exact
engine, and the controller without the rotor inertia ("armature unmodelled").

Cost: one plant step of 10 ms in substeps of <= 1 ms, against a floor measured in the same
run (the same number of bare mj_step calls on the same model). Real time at 100 Hz needs it,
plus the controller's own computation, well under 10 ms.

Writes bench/results/plant.json, plant.md (the table) and plant.png (the plot).
"""

from __future__ import annotations

import pathlib
import statistics
import time

import mujoco
import numpy as np
from common import RESULTS, timed, write

from nao_coop_dynamics.cli.suite_params import check_suite_file
from nao_coop_dynamics.control.control import computed_torque
from nao_coop_dynamics.model.controller_model import controller_dynamics
from nao_coop_dynamics.model.objects import box_object
from nao_coop_dynamics.model.suite import grasped_suite_model, load_suite
from nao_coop_dynamics.sim.closed_loop import demo_timeline, run_lockstep
from nao_coop_dynamics.sim.engines import make_plant
from nao_coop_dynamics.sim.mujoco.mujoco_io import load_mujoco_settings
from nao_coop_dynamics.sim.plant import PlantMismatch
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.model.model import build_model

REPO = pathlib.Path(__file__).resolve().parents[1]
SCHEMES = ("4", "41", "56", "12")
MASS_ERRORS = (-0.5, -0.25, 0.0, 0.25, 0.5)
GAINS = ((100.0, 20.0), (400.0, 40.0), (1600.0, 80.0))
DT, DURATION = 0.01, 6.5


def main() -> None:
    config, table = load_suite()
    values = check_suite_file(None, config, table)  # config/suite.yaml, the nodes' defaults filled in
    common, kinematics = values["controller"], values["kinematics"]
    settings = load_mujoco_settings()
    model, q_grasp = grasped_suite_model(config, common.grasp_nao, common.object_mass, common.object_sides)
    nominal = box_object(build_model(config), q_grasp, common.object_mass, np.asarray(common.object_sides))
    demo_scheme = table.parse(common.initial_scheme)
    timeline = demo_timeline(
        config,
        ClosureKernel(model),
        demo_scheme,
        q_grasp,
        kinematics.demo_offsets,
        kinematics.demo_duration,
        kinematics.demo_moves,
        DT,
        kinematics.singularity_margin,
    )
    dynamics = controller_dynamics(config, model)

    losses = (config.damping, config.friction_loss)  # what the MuJoCo plant has, fed forward

    def run(number, mass_error, kp, kd, engine="mujoco", controller=dynamics, feedforward=True):
        scheme = table.parse(number)
        mismatch = PlantMismatch(object_mass=nominal.mass * (1.0 + mass_error))
        options = {"settings": settings} if engine == "mujoco" else {}
        plant = make_plant(engine, config, q_grasp, nominal, scheme.actuated, mismatch, **options)
        # the controller as the demo runs it: the joint losses fed forward where the plant has them
        friction = losses if engine == "mujoco" and feedforward else None
        result = run_lockstep(
            plant, controller, timeline, [(0.0, scheme)], kp, kd, config.peak_torque, DURATION, DT, friction
        )
        rms, top = result.tracking()
        ratio = float((np.abs(result.tau_applied) / config.peak_torque).max())
        return {
            "scheme": int(number),
            "mask": scheme.mask,
            "engine": engine,
            "mass_error": mass_error,
            "kp": kp,
            "kd": kd,
            "rms_rad": rms,
            "max_rad": top,
            "eta": result.eta(),
            "peak_ratio": ratio,
            "residual_max": float(result.residual.max()),
            "failed": "failed" in result.verdict,
            "saturated_cycles": int(result.saturated.any(axis=1).sum()),
            "friction_feedforward": friction is not None,
        }

    rows = []
    start = time.perf_counter()
    for number in SCHEMES:
        for kp, kd in GAINS:
            for mass_error in MASS_ERRORS:
                rows.append(run(number, mass_error, kp, kd))
    exact_rows = [
        run(number, mass_error, 400.0, 40.0, engine="exact") for number in SCHEMES for mass_error in MASS_ERRORS
    ]
    # the controller before the feed-forward, in the same run: the table must not get worse
    plain_rows = [
        dict(run(number, mass_error, 400.0, 40.0, feedforward=False), case="no friction feed-forward")
        for number in SCHEMES
        for mass_error in MASS_ERRORS
    ]
    unmodelled = controller_dynamics(config, model, armature_modelled=False)
    armature_rows = [
        dict(run(number, 0.0, 400.0, 40.0, controller=unmodelled), case="armature unmodelled") for number in SCHEMES
    ]
    sweep_s = time.perf_counter() - start

    # cost of one 10 ms step, against bare mj_step calls on the same model
    plant = make_plant("mujoco", config, q_grasp, nominal, demo_scheme.actuated, settings=settings)
    q_ref, qd_ref, qdd_ref = timeline.sample(0.0)
    tau = computed_torque(
        dynamics, demo_scheme, plant.q, plant.qd, q_ref, qd_ref, qdd_ref, 400.0, 40.0, config.peak_torque
    ).tau
    substeps = int(np.ceil(DT / settings.timestep - 1e-9))

    def floor():
        for _ in range(substeps):
            mujoco.mj_step(plant.model, plant.data)

    step_times, floor_times, control_times = [], [], []
    for _ in range(20):  # interleaved, so that both see the same machine load
        plant.set_state(q_grasp, np.zeros(10))
        step_times += timed(lambda: plant.step(tau, DT), 20)
        plant.set_state(q_grasp, np.zeros(10))
        floor_times += timed(floor, 20)
        control_times += timed(
            lambda: computed_torque(
                dynamics, demo_scheme, plant.q, plant.qd, q_ref, qd_ref, qdd_ref, 400.0, 40.0, config.peak_torque
            ),
            5,
        )
    step_ms = statistics.median(step_times) * 1e3
    floor_ms = statistics.median(floor_times) * 1e3
    control_ms = statistics.median(control_times) * 1e3

    result = {
        "schemes": list(SCHEMES),
        "mass_errors": list(MASS_ERRORS),
        "gains": [list(g) for g in GAINS],
        "duration_s": DURATION,
        "sweep_wall_s": sweep_s,
        "rows": rows,
        "exact": exact_rows,
        "armature_unmodelled": armature_rows,
        "no_friction_feedforward": plain_rows,
        "cost": {
            "step_ms": step_ms,
            "substeps": substeps,
            "floor_ms": floor_ms,
            "ratio_to_floor": step_ms / floor_ms,
            "controller_ms": control_ms,
            "budget_ms": DT * 1e3,
            "budget_fraction": (step_ms + control_ms) / (DT * 1e3),
        },
    }
    table_md = markdown(rows, exact_rows, armature_rows, plain_rows)
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "plant.md").write_text(table_md)
    plot(rows, RESULTS / "plant.png")
    print(table_md)
    print(
        f"MuJoCo step of {DT * 1e3:.0f} ms in {substeps} substeps: {step_ms:.3f} ms (median), floor "
        f"({substeps} bare mj_step) {floor_ms:.3f} ms, ratio {step_ms / floor_ms:.2f}; controller "
        f"{control_ms:.3f} ms; together {100 * result['cost']['budget_fraction']:.1f} % of the 10 ms budget"
    )
    runs = len(rows) + len(exact_rows) + len(armature_rows) + len(plain_rows)
    print(f"sweep: {runs} runs of {DURATION} s in {sweep_s:.1f} s")
    print(f"wrote {write('plant', result)}, {RESULTS / 'plant.md'}, {RESULTS / 'plant.png'}")


def markdown(rows, exact_rows, armature_rows, plain_rows) -> str:
    lines = [
        "Tracking rms [mrad] (max [mrad]) and eta [N^2 m^2 s] on the MuJoCo plant, object-mass error of the "
        "plant in columns (the controller is told the nominal mass, and feeds the joint losses forward); "
        "peak ratio: the largest applied |tau| / peak torque over the run.",
        "",
    ]
    errors = sorted({r["mass_error"] for r in rows})
    lines.append(
        "| scheme | kp/kd | "
        + " | ".join(f"{100 * e:+.0f} %" for e in errors)
        + " | eta at 0 % | peak ratio at +50 % |"
    )
    lines.append("|---|---|" + "---|" * len(errors) + "---|---|")
    for key in sorted({(r["scheme"], r["kp"], r["kd"]) for r in rows}, key=lambda k: (SCHEMES.index(str(k[0])), k[1])):
        cells = [r for r in rows if (r["scheme"], r["kp"], r["kd"]) == key]
        cells.sort(key=lambda r: r["mass_error"])
        text = [("FAILED" if r["failed"] else f"{1e3 * r['rms_rad']:.1f} ({1e3 * r['max_rad']:.1f})") for r in cells]
        nominal = [r for r in cells if r["mass_error"] == 0.0][0]
        heaviest = cells[-1]
        lines.append(
            f"| {key[0]} | {key[1]:g}/{key[2]:g} | " + " | ".join(text) + f" | {nominal['eta']:.2f} | "
            f"{heaviest['peak_ratio']:.2f} |"
        )
    lines += [
        "",
        "The same sweep on the exact engine (no friction, rigid closure), kp/kd 400/40: rms [mrad] (max).",
        "",
        "| scheme | " + " | ".join(f"{100 * e:+.0f} %" for e in errors) + " | eta at 0 % |",
        "|---|" + "---|" * len(errors) + "---|",
    ]
    for number in SCHEMES:
        cells = sorted((r for r in exact_rows if r["scheme"] == int(number)), key=lambda r: r["mass_error"])
        text = [("FAILED" if r["failed"] else f"{1e3 * r['rms_rad']:.2f} ({1e3 * r['max_rad']:.2f})") for r in cells]
        eta = [r["eta"] for r in cells if r["mass_error"] == 0.0][0]
        lines.append(f"| {number} | " + " | ".join(text) + f" | {eta:.2f} |")
    lines += [
        "",
        "The same on MuJoCo without the friction feed-forward (the controller before it), kp/kd 400/40.",
        "",
        "| scheme | " + " | ".join(f"{100 * e:+.0f} %" for e in errors) + " |",
        "|---|" + "---|" * len(errors),
    ]
    for number in SCHEMES:
        cells = sorted((r for r in plain_rows if r["scheme"] == int(number)), key=lambda r: r["mass_error"])
        text = [("FAILED" if r["failed"] else f"{1e3 * r['rms_rad']:.1f} ({1e3 * r['max_rad']:.1f})") for r in cells]
        lines.append(f"| {number} | " + " | ".join(text) + " |")
    lines += [
        "",
        "Nominal object, kp/kd 400/40, MuJoCo, the controller ignoring the rotor inertia (armature unmodelled).",
        "",
        "| scheme | rms (max) [mrad] | eta |",
        "|---|---|---|",
    ]
    for unmodelled in armature_rows:
        lines.append(
            f"| {unmodelled['scheme']} | {1e3 * unmodelled['rms_rad']:.1f} ({1e3 * unmodelled['max_rad']:.1f})"
            f" | {unmodelled['eta']:.2f} |"
        )
    return "\n".join(lines) + "\n"


def plot(rows, path: pathlib.Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    for index, number in enumerate(SCHEMES):
        color = f"C{index}"
        for (kp, _), style in zip(GAINS, (":", "-", "--")):
            cells = sorted(
                (r for r in rows if r["scheme"] == int(number) and r["kp"] == kp), key=lambda r: r["mass_error"]
            )
            x = [100 * r["mass_error"] for r in cells]
            label = f"no. {number}, kp {kp:g}" if kp == 400.0 else None
            left.plot(x, [1e3 * r["rms_rad"] for r in cells], style, color=color, label=label)
            if kp == 400.0:
                right.plot(x, [r["eta"] for r in cells], style, color=color, label=f"no. {number}")
    left.set_xlabel("object-mass error of the plant [%]")
    left.set_ylabel("tracking rms [mrad]")
    left.set_title("tracking (dotted kp 100, solid 400, dashed 1600)")
    left.legend(fontsize=8)
    right.set_xlabel("object-mass error of the plant [%]")
    right.set_ylabel("eta [N^2 m^2 s]")
    right.set_title("eta of the applied torques, kp 400")
    right.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=110)


if __name__ == "__main__":
    main()
