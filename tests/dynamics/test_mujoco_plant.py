"""The controller against the MuJoCo plant, in-process, lock-step, no ROS.

The controller's law is computed_torque on the CLIDM of the object it is told about (with the
configured rotor inertia); the reference is the kinematics node's demo (config/suite.yaml).
Bounds are from measurement (docs/model.md, "The controller against MuJoCo"), with a margin:
nominal demo rms 0.028 rad, max 0.038 rad (all 10 joints), closure residual 1.7e-4; the same
run on the exact engine: rms 1.1e-3, max 3.0e-3.
"""

from __future__ import annotations

import pathlib

import numpy as np
import pytest

from nao_coop_dynamics.cli.suite_params import check_suite_file
from nao_coop_dynamics.model.controller_model import controller_dynamics
from nao_coop_dynamics.model.objects import box_object
from nao_coop_dynamics.model.suite import grasped_suite_model
from nao_coop_dynamics.sim.closed_loop import demo_timeline, run_lockstep
from nao_coop_dynamics.sim.engines import make_plant
from nao_coop_dynamics.sim.mujoco.mujoco_io import load_mujoco_settings
from nao_coop_dynamics.sim.plant import PlantMismatch, Push
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.schemes import SchemeTable

REPO = pathlib.Path(__file__).resolve().parents[2]
DT = 0.01  # the driver's 100 Hz
DEMO_END = 6.0  # 4 moves of 1.5 s


class Setup:
    def __init__(self, config):
        self.config = config
        self.table = SchemeTable(load_table2())
        values = check_suite_file(None, config, self.table)  # config/suite.yaml, the nodes' defaults filled in
        controller, kinematics = values["controller"], values["kinematics"]
        common = {k: getattr(controller, k) for k in ("grasp_nao", "object_mass", "object_sides", "initial_scheme")}
        controller = {"kp": controller.kp, "kd": controller.kd}
        kinematics = {
            k: getattr(kinematics, k) for k in ("demo_offsets", "demo_duration", "demo_moves", "singularity_margin")
        }
        self.settings = load_mujoco_settings()
        self.model, self.q_grasp = grasped_suite_model(
            config, common["grasp_nao"], common["object_mass"], common["object_sides"]
        )
        self.object = box_object(
            build_model(config), self.q_grasp, common["object_mass"], np.asarray(common["object_sides"], float)
        )
        self.mass = common["object_mass"]
        self.initial = self.table.parse(common["initial_scheme"])
        self.kp, self.kd = controller["kp"], controller["kd"]
        self.timeline = demo_timeline(
            config,
            ClosureKernel(self.model),
            self.initial,
            self.q_grasp,
            kinematics["demo_offsets"],
            kinematics["demo_duration"],
            kinematics["demo_moves"],
            DT,
            kinematics["singularity_margin"],
        )
        self.dynamics = controller_dynamics(config, self.model)

    def plant(self, engine="mujoco", mismatch=None):
        options = {"settings": self.settings} if engine == "mujoco" else {}
        return make_plant(engine, self.config, self.q_grasp, self.object, self.initial.actuated, mismatch, **options)

    def run(self, plant, duration=6.5, schemes=None, timeline=None, friction=None):
        return run_lockstep(
            plant,
            self.dynamics,
            timeline or self.timeline,
            schemes or [(0.0, self.initial)],
            self.kp,
            self.kd,
            self.config.peak_torque,
            duration,
            DT,
            friction,
        )


@pytest.fixture(scope="module")
def setup(config):
    return Setup(config)


@pytest.fixture(scope="module")
def nominal(setup):
    return setup.run(setup.plant(), duration=8.0)


def longest_run(flags: np.ndarray) -> int:
    best = current = 0
    for flag in flags:
        current = current + 1 if flag else 0
        best = max(best, current)
    return best


def test_demo_tracking_on_mujoco_with_the_nominal_object(setup, nominal):
    rms, top = nominal.tracking()
    assert rms < 0.045 and top < 0.06, (rms, top)  # measured 0.028, 0.038 rad
    assert set(nominal.verdict) == {"ok"}
    assert set(nominal.status) == {"ok"}
    assert nominal.residual.max() < setup.settings.closure_warn  # measured 1.7e-4
    assert nominal.residual.min() > 0.0  # a soft weld is never exactly closed
    assert not nominal.saturated.any()


def test_the_joint_losses_fed_forward_bring_mujoco_within_5_mrad(setup, nominal):
    """The description's damping and dry friction (what the MuJoCo plant has) fed forward."""
    fed = setup.run(setup.plant(), duration=8.0, friction=(setup.config.damping, setup.config.friction_loss))
    rms, top = fed.tracking()
    assert rms < 5e-3, (rms, top)  # measured 0.9 mrad rms in the lock-step demo
    assert rms < 0.2 * nominal.tracking()[0]  # a fifth of the error without it, at most
    assert set(fed.verdict) == {"ok"} and not fed.saturated.any()


def test_the_same_demo_on_the_exact_engine_tracks_far_better(setup, nominal):
    """The exact engine shares the controller's equations; MuJoCo has friction and soft welds."""
    exact = setup.run(setup.plant("exact"))
    rms, top = exact.tracking()
    assert rms < 2e-3 and top < 5e-3, (rms, top)  # measured 1.1e-3, 3.0e-3 rad
    assert exact.residual.max() < 1e-9
    assert nominal.tracking(0.0)[0] > 5 * rms


def test_object_30_percent_heavier_degrades_but_stays_bounded(setup, nominal):
    heavy = setup.run(setup.plant(mismatch=PlantMismatch(object_mass=1.3 * setup.mass)), duration=8.0)
    rms, top = heavy.tracking()
    assert rms > nominal.tracking()[0]  # degraded
    assert rms < 0.06 and top < 0.08, (rms, top)  # measured 0.033, 0.043 rad
    assert set(heavy.verdict) <= {"ok", "closure_warning"}
    at_peak = (np.abs(heavy.tau_applied) >= 0.999 * setup.config.peak_torque).any(axis=1)
    assert longest_run(at_peak) * DT <= 0.1  # no motor at its peak for more than 0.1 s (measured: never)


def test_a_push_on_the_object_is_recovered_from(setup, nominal):
    """5 N sideways on the object for 0.1 s, while it rests at the end of the demo: the error
    comes back to within 5 mrad of the unpushed run's within 0.5 s of the end of the push
    (measured: 0.2 s)."""
    start, length = 6.5, 0.1
    push = Push(time=start, duration=length, wrench=np.array([0.0, 5.0, 0.0, 0.0, 0.0, 0.0]))
    pushed = setup.run(setup.plant(mismatch=PlantMismatch(push=push)), duration=8.0)
    error = np.linalg.norm(pushed.q_ref - pushed.q, axis=1)
    reference = np.linalg.norm(nominal.q_ref - nominal.q, axis=1)
    during = slice(int(start / DT), int((start + length) / DT) + 5)
    assert (error[during] - reference[during]).max() > 0.02  # the push did move the arms
    recovered = int((start + length + 0.5) / DT)
    assert np.all(error[recovered:] - reference[recovered:] < 0.005)
    assert set(pushed.verdict) <= {"ok", "closure_warning"}


def test_a_switch_mid_motion_never_mixes_two_schemes(setup):
    """Table 2 no. 4 -> 41 at 2.5 s, as in the demo: at every cycle the controller's scheme is the
    plant's live motors, and only those apply torque."""
    first, second = setup.initial, setup.table.parse("41")
    run = setup.run(setup.plant(), schemes=[(0.0, first), (2.5, second)])
    switch = int(round(2.5 / DT))
    for k, scheme in enumerate(run.controller_scheme):
        live = np.zeros(10, bool)
        live[scheme.actuated] = True
        assert np.array_equal(run.plant_live[k], live), k
        assert np.all(run.tau_applied[k][~live] == 0.0), k
        assert np.all(run.tau_command[k][~live] == 0.0), k
        assert scheme == (first if k < switch else second), k
    assert np.any(run.tau_applied[switch][second.actuated] != 0.0)
    rms, top = run.tracking()
    assert rms < 0.045 and top < 0.06, (rms, top)
    assert set(run.verdict) <= {"ok", "closure_warning"}


class BeyondTheLimit:
    """A reference holding the grasp but joint j 0.5 rad beyond its range."""

    def __init__(self, q: np.ndarray, j: int, target: float):
        self.q = np.array(q, float)
        self.q[j] = target

    def sample(self, t: float):
        return self.q, np.zeros(10), np.zeros(10)


def test_a_joint_driven_into_its_limit_stops_there_and_saturation_is_reported(setup):
    j = 0  # RShoulderPitch, actuated in scheme 4
    upper = setup.config.upper_mdh[j]
    plant = setup.plant()
    run = setup.run(plant, duration=3.0, timeline=BeyondTheLimit(setup.q_grasp, j, upper + 0.5))
    assert set(run.verdict) <= {"ok", "closure_warning"}  # no divergence
    q = run.q[:, j]
    assert q.max() < upper + 0.01  # the soft limit lets it in by millimetres, no more
    assert abs(plant.q[j] - upper) < 0.01 and np.abs(plant.qd).max() < 0.05  # stopped at the limit
    assert run.saturated[:, j].mean() > 0.5  # the controller says it cannot follow
    lower, high = setup.config.lower_mdh, setup.config.upper_mdh
    assert np.all(run.q > lower - 0.01) and np.all(run.q < high + 0.01)


def test_armature_unmodelled_tracks_worse(setup, nominal):
    """The controller without the rotor inertia (a third of the mass it moves) lags."""
    dynamics = controller_dynamics(setup.config, setup.model, armature_modelled=False)
    run = run_lockstep(
        setup.plant(),
        dynamics,
        setup.timeline,
        [(0.0, setup.initial)],
        setup.kp,
        setup.kd,
        setup.config.peak_torque,
        6.5,
        DT,
    )
    assert run.tracking()[0] > 1.5 * nominal.tracking()[0]  # measured 0.078 against 0.028 rad
