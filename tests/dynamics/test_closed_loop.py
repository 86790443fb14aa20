"""The controller against a plant in lock-step (sim/closed_loop.py): the demo's reference, a switch in one
cycle for both, the run's figures.

The demo's tracking on both engines is tests/dynamics/test_mujoco_plant.py's.
"""

from __future__ import annotations

import numpy as np
import pytest

from nao_coop_dynamics.model.suite import grasped_suite_model, suite_dynamics, suite_object
from nao_coop_dynamics.sim.closed_loop import LoopRun, demo_timeline, run_lockstep
from nao_coop_dynamics.sim.exact import exact_plant
from nao_coop_kinematics.closure.closure_kernel import ClosureKernel
from nao_coop_kinematics.schemes import parse_mask

GRASP_NAO = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]  # config/suite.yaml
SIDES = [0.1, 0.05, 0.05]
FIRST, SECOND = parse_mask("11100-00100"), parse_mask("10100-10001")  # Table 2 no. 4 and no. 41
DT = 0.01


@pytest.fixture(scope="module")
def setup(config):
    model, q = grasped_suite_model(config, GRASP_NAO, 0.2, SIDES)
    timeline = demo_timeline(config, ClosureKernel(model), FIRST, q, [0.1, 0.1, 0.1, 0.1], 0.5, 2, DT, 1e-3)
    return model, q, timeline


def test_the_demo_goes_out_by_the_offsets_and_back(config, setup):
    _, q, timeline = setup
    assert timeline.end_time == pytest.approx(1.0)
    out = timeline.sample(0.5)[0]
    np.testing.assert_allclose(
        config.to_nao(out)[FIRST.actuated], np.asarray(GRASP_NAO)[FIRST.actuated] + 0.1, atol=1e-9
    )
    np.testing.assert_allclose(timeline.end_configuration(), q, atol=1e-8)


def test_a_switch_takes_effect_in_the_controller_and_the_plant_in_the_same_cycle(config, setup):
    _, q, timeline = setup
    grasped, _ = suite_object(config, GRASP_NAO, 0.2, SIDES)
    plant = exact_plant(config, q, grasped, FIRST.actuated)
    dynamics = suite_dynamics(config, GRASP_NAO, 0.2, SIDES, armature_modelled=True)
    run = run_lockstep(
        plant, dynamics, timeline, [(0.0, FIRST), (0.2, SECOND)], 400.0, 40.0, config.peak_torque, 0.4, DT
    )
    assert len(run.t) == 40 and set(run.verdict) == {"ok"}
    for scheme, live in zip(run.controller_scheme, run.plant_live):
        assert np.flatnonzero(live).tolist() == scheme.actuated
    assert run.controller_scheme[19] == FIRST and run.controller_scheme[20] == SECOND
    assert np.all(run.tau_applied[:, [j for j in range(10) if j not in FIRST.actuated + SECOND.actuated]] == 0.0)
    rms, worst = run.tracking()
    assert rms <= worst < 0.01  # the computed torque follows a 0.1 rad move to well under 0.01 rad


def synthetic_run(error, tau, dt=0.1):
    n = len(error)
    q_ref = np.zeros((n, 10))
    q = q_ref.copy()
    q[:, 0] = error
    flags = np.zeros((n, 10), bool)
    return LoopRun(
        t=np.arange(n) * dt, q=q, q_ref=q_ref, tau_command=tau, tau_applied=tau, residual=np.zeros(n),
        saturated=flags, status=["ok"] * n, controller_scheme=[FIRST] * n, plant_live=flags, verdict=["ok"] * n,
    )  # fmt: skip


def test_tracking_and_eta_of_a_run():
    tau = np.zeros((4, 10))
    tau[:, 0] = 2.0
    run = synthetic_run(np.array([0.0, 3.0, 4.0, 0.0]), tau)
    assert run.tracking() == pytest.approx((np.sqrt(25.0 / 4), 4.0))
    assert run.tracking(start=0.15) == pytest.approx((np.sqrt(16.0 / 2), 4.0))  # from the third cycle
    assert run.eta() == pytest.approx(3 * 4.0 * 0.1)  # power.py's trapezoid: 3 intervals of tau.tau 4, 0.1 s
