"""The plant interface: the exact wrapper is the driver's integration; the MuJoCo plant's
state, schemes, substeps, free steps and mismatch parameters; the controller's armature."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.model.clidm import PassiveFriction
from nao_coop_dynamics.model.controller_model import controller_dynamics, with_armature
from nao_coop_dynamics.model.direct import ClosedChainDynamics
from nao_coop_dynamics.model.objects import random_object
from nao_coop_dynamics.sim.engines import make_plant
from nao_coop_dynamics.sim.mujoco.mujoco_io import load_mujoco_settings
from nao_coop_dynamics.sim.mujoco.mujoco_model import OBJECT_BODY, body_pose
from nao_coop_dynamics.sim.plant import PlantMismatch, Push, step_verdict
from nao_coop_kinematics.closure.sampling import random_grasp
from nao_coop_kinematics.model.model import with_grasp

ACTUATED = [0, 1, 2, 7]  # Table 2 no. 4, 11100-00100
seeds = st.integers(min_value=0, max_value=2**32 - 1)


@pytest.fixture(scope="module")
def mj_settings():
    return load_mujoco_settings()


def grasp(config, model, seed):
    rng = np.random.default_rng(seed)
    q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    return q, random_object(model, q, (0.05, 0.5), (0.03, 0.15), rng), rng


def test_exact_plant_steps_as_the_driver_integrates(config, model):
    q, grasped, rng = grasp(config, model, 11)
    plant = make_plant(
        "exact", config, q, grasped, ACTUATED, armature=False, passive_friction=PassiveFriction(viscous=0.02)
    )
    passive = np.ones(10, bool)
    passive[ACTUATED] = False
    reference = ClosedChainDynamics(with_grasp(model, q, grasped), PassiveFriction(viscous=0.02), passive=passive)
    tau = rng.normal(size=10) * 0.1
    step = plant.step(tau, 0.01)
    applied = np.where(passive, 0.0, tau)
    q_ref, qd_ref, residual = reference.step(q, np.zeros(10), applied, 0.01)
    # the plant integrates with the compiled kernel; the Python KKT is its reference (1e-10)
    np.testing.assert_allclose(step.q, q_ref, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(step.qd, qd_ref, rtol=1e-10, atol=1e-10)
    assert step.residual < 1e-12 and residual < 1e-12
    assert np.array_equal(step.tau, applied) and plant.t == pytest.approx(0.01)
    free = plant.step_free(0.01, 0.05, 0.001)
    q_free, qd_free = q_ref, qd_ref
    for _ in range(10):
        q_free, qd_free, _ = reference.step(q_free, qd_free, -0.05 * qd_free, 0.001)
    assert np.allclose(free.q, q_free, atol=1e-14) and np.allclose(free.qd, qd_free, atol=1e-14)


def test_unknown_engine_and_bad_mismatch_are_one_line_errors(config, model):
    q, grasped, _ = grasp(config, model, 1)
    with pytest.raises(ValueError, match="engine must be one of exact, mujoco, got 'bullet'"):
        make_plant("bullet", config, q, grasped, ACTUATED)
    with pytest.raises(ValueError, match="object_mass must be positive"):
        PlantMismatch(object_mass=-1.0)
    with pytest.raises(ValueError, match="link_mass_scale"):
        PlantMismatch(link_mass_scale=0.0)
    with pytest.raises(ValueError, match="no push"):
        make_plant("exact", config, q, grasped, ACTUATED, PlantMismatch(push=Push(0.0, 0.1, np.zeros(6))))


@settings(max_examples=10, deadline=None)
@given(seed=seeds)
def test_mujoco_set_state_puts_the_object_on_the_hands(config, model, mj_settings, seed):
    """After set_state at a closed state the welds are satisfied exactly."""
    q, grasped, _ = grasp(config, model, seed)
    plant = make_plant("mujoco", config, q, grasped, ACTUATED, settings=mj_settings)
    qd = np.zeros(10)
    plant.set_state(q, qd)
    assert plant.residual() < 1e-12
    equality = plant.data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    assert np.abs(plant.data.efc_pos[equality]).max() < 1e-12
    assert np.array_equal(plant.q, q)


def test_mujoco_object_velocity_follows_the_hand(config, model, mj_settings):
    """set_state with rates: the welds' velocity error (efc_vel) is zero at a closed state."""
    from nao_coop_kinematics.schemes import parse_mask

    q, grasped, rng = grasp(config, model, 5)
    dynamics = controller_dynamics(config, with_grasp(model, q, grasped))
    qd = dynamics.chain.velocities(q, parse_mask("11100-00100"), rng.normal(size=4) * 0.3)
    plant = make_plant("mujoco", config, q, grasped, ACTUATED, settings=mj_settings)
    plant.set_state(q, qd)
    equality = plant.data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    assert np.abs(plant.data.efc_vel[equality]).max() < 1e-10


def test_mujoco_passive_joints_get_no_motor_torque_and_substeps_are_at_most_1_ms(config, model, mj_settings):
    q, grasped, _ = grasp(config, model, 2)
    plant = make_plant("mujoco", config, q, grasped, ACTUATED, settings=mj_settings)
    step = plant.step(np.full(10, 10.0), 0.01)  # far above every peak
    live = np.zeros(10, bool)
    live[ACTUATED] = True
    assert np.array_equal(step.tau[~live], np.zeros(6))
    assert np.allclose(step.tau[live], config.peak_torque[live])  # clamped at the peak
    assert plant.model.opt.timestep <= 0.001 + 1e-15
    plant.set_scheme([3, 4, 5, 6])
    step = plant.step(np.ones(10) * 0.1, 0.0125)
    assert np.array_equal(np.nonzero(step.tau)[0], [3, 4, 5, 6])
    assert plant.model.opt.timestep == pytest.approx(0.0125 / 13)
    assert plant.t == pytest.approx(0.0225)


def test_mujoco_free_steps_bring_the_arms_to_rest(config, model, mj_settings):
    q, grasped, _ = grasp(config, model, 4)
    plant = make_plant("mujoco", config, q, grasped, ACTUATED, settings=mj_settings)
    speeds = []
    for _ in range(300):
        step = plant.step_free(0.01, 0.05, 0.001)
        speeds.append(np.abs(step.qd).max())
        assert step_verdict(plant, step, 20.0) != "failed"
    assert speeds[-1] < 0.1 * max(speeds)


def test_mismatch_changes_the_plant_only(config, model, mj_settings):
    q, grasped, _ = grasp(config, model, 8)
    offset = np.array([0.01, -0.02, 0.005])
    mismatch = PlantMismatch(object_mass=2.0 * grasped.mass, com_offset=offset, link_mass_scale=1.2)
    plant = make_plant("mujoco", config, q, grasped, ACTUATED, mismatch, settings=mj_settings)
    body = plant.model.body(OBJECT_BODY).id
    assert plant.model.body_mass[body] == pytest.approx(2.0 * grasped.mass)
    assert np.allclose(plant.model.body_mass[1:11], 1.2 * np.array([link.mass for link in config.nao_links]))
    data = pin.Model(model).createData()
    pin.forwardKinematics(model, data, q)
    expected = data.oMi[5].act(np.asarray(grasped.com) + offset)
    assert np.allclose(body_pose(plant.model, plant.data, OBJECT_BODY).translation, expected, atol=1e-12)
    exact = make_plant("exact", config, q, grasped, ACTUATED, mismatch)
    assert exact.model.inertias[5].mass == pytest.approx(1.2 * config.nao_links[4].mass + 2.0 * grasped.mass)


def test_a_push_acts_only_while_it_lasts(config, model, mj_settings):
    q, grasped, _ = grasp(config, model, 9)
    wrench = np.array([0.0, 0.0, 3.0, 0.0, 0.0, 0.0])
    plant = make_plant(
        "mujoco", config, q, grasped, ACTUATED, PlantMismatch(push=Push(0.02, 0.03, wrench)), settings=mj_settings
    )
    body = plant.model.body(OBJECT_BODY).id
    seen = []
    for _ in range(8):
        plant.step(np.zeros(10), 0.01)
        seen.append(plant.data.xfrc_applied[body, 2])
    assert seen == [0.0, 0.0, 3.0, 3.0, 3.0, 0.0, 0.0, 0.0]


def test_with_armature_adds_the_rotor_inertia_to_the_mass_matrix(config, model):
    with_rotor = with_armature(model, config.armature)
    q = np.zeros(10)
    difference = pin.crba(with_rotor, with_rotor.createData(), q) - pin.crba(model, model.createData(), q)
    assert np.allclose(np.triu(difference), np.diag(config.armature))
    assert np.all(model.armature == 0.0)  # the original is unchanged
    with pytest.raises(ValueError, match="armature must be 10 values"):
        with_armature(model, -config.armature)


@pytest.mark.parametrize("engine", ["exact", "mujoco"])
def test_advance_holds_the_state_at_rest_after_a_failed_step(config, model, mj_settings, engine):
    from nao_coop_dynamics.sim.plant import advance

    q, grasped, _ = grasp(config, model, 12)
    options = {"settings": mj_settings} if engine == "mujoco" else {}
    plant = make_plant(engine, config, q, grasped, ACTUATED, **options)
    step, verdict = advance(plant, np.full(10, 0.5), 0.01, 0.05, 0.001, runaway_speed=20.0)
    assert verdict in ("ok", "closure_warning") and np.abs(step.qd).max() > 0.0
    moved = plant.q
    step, verdict = advance(plant, np.full(10, 0.5), 0.01, 0.05, 0.001, runaway_speed=1e-9)  # any motion fails
    assert verdict == "failed"
    assert np.array_equal(step.q, moved) and np.array_equal(plant.q, moved)
    assert np.all(step.qd == 0.0) and np.all(plant.qd == 0.0)
    step, verdict = advance(plant, None, 0.01, 0.05, 0.001, runaway_speed=20.0)  # no command: damping only
    assert verdict in ("ok", "closure_warning")
    assert float(step.tau @ step.qd) < 0.0  # a damping torque (MuJoCo: at the last substep's velocity)
    assert np.abs(step.tau).max() <= 0.05 * np.abs(step.qd).max() * 1.5


def test_a_diverged_mujoco_step_is_a_failed_step(config, model, mj_settings, tmp_path, monkeypatch):
    """MuJoCo resets a diverged simulation to its reference pose: the plant reports the step failed."""
    monkeypatch.chdir(tmp_path)  # MuJoCo writes its warning to MUJOCO_LOG.TXT in the working directory
    q, grasped, _ = grasp(config, model, 13)
    plant = make_plant("mujoco", config, q, grasped, ACTUATED, settings=mj_settings)
    plant.data.qvel[:10] = 1e12  # beyond anything the integrator survives
    step = plant.step(np.zeros(10), 0.01)
    assert step.residual == np.inf and step_verdict(plant, step, 20.0) == "failed"


def test_the_damping_torque_is_minus_damping_qd_a_faulty_motor_within_its_peak():
    from nao_coop_dynamics.sim.faults import MotorFault
    from nao_coop_dynamics.sim.plant import damping_torque

    qd = np.array([1.0, -2.0, 3.0])
    np.testing.assert_array_equal(damping_torque(0.5, qd, (), 0.0), [-0.5, 1.0, -1.5])
    faults = (MotorFault(1, 1.0, 0.0), MotorFault(2, 0.0, 0.2))  # joint 1 lost from 1 s, joint 2 weak
    np.testing.assert_array_equal(damping_torque(0.5, qd, faults, 0.5), [-0.5, 1.0, -0.2])
    np.testing.assert_array_equal(damping_torque(0.5, qd, faults, 1.5), [-0.5, 0.0, -0.2])
