"""The MuJoCo model against the project's own: inverse dynamics (mj_inverse vs Pinocchio's
RNEA of the tree with the object on link 5) and forward kinematics, at random states; the
model's limits, actuators and losses are those of the config; the welds close the chain."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.model.objects import random_object
from nao_coop_dynamics.sim.mujoco.mujoco_io import load_mujoco_settings
from nao_coop_dynamics.sim.mujoco.mujoco_model import (
    OBJECT_BODY,
    PlantBuild,
    body_pose,
    build_mujoco_model,
    hands_residual,
    link_body,
)
from nao_coop_kinematics.closure.sampling import random_grasp
from nao_coop_kinematics.model.model import grasp_placement, with_grasp

seeds = st.integers(min_value=0, max_value=2**32 - 1)


@pytest.fixture(scope="module")
def mj_settings():
    return load_mujoco_settings()


def random_grasped(config, model, seed):
    rng = np.random.default_rng(seed)
    q_grasp = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    grasped = random_object(model, q_grasp, (0.05, 0.5), (0.03, 0.15), rng)
    return q_grasp, grasped, rng


@settings(max_examples=30, deadline=None)
@given(seed=seeds)
def test_inverse_dynamics_equals_pinocchio_rnea_of_the_tree(config, model, mj_settings, seed):
    q_grasp, grasped, rng = random_grasped(config, model, seed)
    tree = with_grasp(model, q_grasp, grasped)
    mj_model = build_mujoco_model(config, mj_settings, PlantBuild(q_grasp, grasped, losses=False, rigid_object=True))
    mj_model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)  # no limit forces either
    data = mujoco.MjData(mj_model)
    q = rng.uniform(config.lower_mdh, config.upper_mdh)
    qd, qdd = rng.normal(size=10) * 2.0, rng.normal(size=10) * 10.0
    data.qpos[:], data.qvel[:], data.qacc[:] = q, qd, qdd
    mujoco.mj_inverse(mj_model, data)
    expected = pin.rnea(tree, tree.createData(), q, qd, qdd)
    scale = max(1e-3, float(np.abs(expected).max()))
    assert np.abs(data.qfrc_inverse - expected).max() < 1e-9 * scale + 1e-12, (data.qfrc_inverse, expected)


def test_armature_enters_inverse_dynamics_as_in_pinocchio(config, model, mj_settings):
    """With the losses on (damping and friction off by zero velocity and no constraints),
    the armature adds exactly what Pinocchio's model.armature adds."""
    q_grasp, grasped, rng = random_grasped(config, model, 7)
    tree = with_grasp(model, q_grasp, grasped)
    tree.armature = config.armature
    mj_model = build_mujoco_model(config, mj_settings, PlantBuild(q_grasp, grasped, rigid_object=True))
    mj_model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
    data = mujoco.MjData(mj_model)
    q, qdd = rng.uniform(config.lower_mdh, config.upper_mdh), rng.normal(size=10)
    data.qpos[:], data.qacc[:] = q, qdd
    mujoco.mj_inverse(mj_model, data)
    expected = pin.rnea(tree, tree.createData(), q, np.zeros(10), qdd)
    assert np.allclose(data.qfrc_inverse, expected, atol=1e-10)


@settings(max_examples=30, deadline=None)
@given(seed=seeds)
def test_forward_kinematics_equals_the_project_s(config, model, mj_settings, seed):
    q_grasp, grasped, rng = random_grasped(config, model, seed)
    tree = with_grasp(model, q_grasp, grasped)
    tree_data = tree.createData()
    mj_model = build_mujoco_model(config, mj_settings, PlantBuild(q_grasp, grasped, losses=False, rigid_object=True))
    data = mujoco.MjData(mj_model)
    q = rng.uniform(config.lower_mdh, config.upper_mdh)
    data.qpos[:] = q
    mujoco.mj_kinematics(mj_model, data)
    pin.framesForwardKinematics(tree, tree_data, q)
    for j in range(1, 11):
        pose = body_pose(mj_model, data, link_body(j))
        assert np.allclose(pose.homogeneous, tree_data.oMi[j].homogeneous, atol=1e-12), j
    # the object's centre of mass rides on link 5 where the project puts it
    com_world = tree_data.oMi[5].act(np.asarray(grasped.com))
    assert np.allclose(body_pose(mj_model, data, OBJECT_BODY).translation, com_world, atol=1e-12)


def test_limits_actuators_and_losses_come_from_the_config(config, model, mj_settings):
    q_grasp, grasped, _ = random_grasped(config, model, 3)
    mj_model = build_mujoco_model(config, mj_settings, PlantBuild(q_grasp, grasped))
    assert np.allclose(mj_model.jnt_range[:10], np.column_stack([config.lower_mdh, config.upper_mdh]))
    assert mj_model.jnt_limited[:10].all()
    assert np.allclose(mj_model.actuator_ctrlrange, np.column_stack([-config.peak_torque, config.peak_torque]))
    assert np.allclose(mj_model.actuator_forcerange, np.column_stack([-config.peak_torque, config.peak_torque]))
    assert np.allclose(mj_model.dof_armature[:10], config.armature)
    assert np.allclose(mj_model.dof_damping[:10], config.damping)
    assert np.allclose(mj_model.dof_frictionloss[:10], config.friction_loss)
    assert mj_model.neq == 2 and mj_model.nv == 16  # two welds; 10 joints and the object's free joint
    assert np.allclose(mj_model.body_mass[1:11], [link.mass for link in config.nao_links])


@settings(max_examples=15, deadline=None)
@given(seed=seeds)
def test_welds_hold_the_object_where_the_grasp_puts_it(config, model, mj_settings, seed):
    """At the grasp the welds are satisfied exactly; after the arms fall freely for 0.2 s
    (no motor torque) the hands are still closed to within the soft weld's residual."""
    q_grasp, grasped, _ = random_grasped(config, model, seed)
    mj_model = build_mujoco_model(config, mj_settings, PlantBuild(q_grasp, grasped))
    data = mujoco.MjData(mj_model)
    data.qpos[:10] = q_grasp
    mujoco.mj_forward(mj_model, data)
    grasp = grasp_placement(model, q_grasp)
    assert hands_residual(mj_model, data, grasp) < 1e-12
    assert np.abs(data.efc_pos[data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY]).max() < 1e-12
    residuals = []
    for _ in range(200):
        mujoco.mj_step(mj_model, data)
        residuals.append(hands_residual(mj_model, data, grasp))
    assert np.all(np.isfinite(data.qpos))
    assert max(residuals) < mj_settings.closure_fail
    assert residuals[-1] > 0.0  # soft: never exactly closed once the arms move
