"""The suite's shared set-up (model/suite.py): the grasp from NAO's angles, the object, the controller's CLIDM."""

from __future__ import annotations

import numpy as np
import pytest

from nao_coop_dynamics.model.objects import box_object
from nao_coop_dynamics.model.suite import (
    grasped_suite_model,
    load_suite,
    suite_dynamics,
    suite_object,
    suite_redundant_dynamics,
)
from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.model.model import RIGHT_HAND_JOINT, build_model

GRASP = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]  # config/suite.yaml
SIDES = [0.1, 0.05, 0.05]


@pytest.fixture(scope="module")
def suite():
    return load_suite()


def test_the_table_and_the_robot(suite):
    config, table = suite
    assert len(config.mdh) == 10 and len(table.distinct()) == 110


def test_the_grasped_model_holds_the_box_at_the_grasp(suite):
    config, _ = suite
    model, q = grasped_suite_model(config, GRASP, 0.2, SIDES)
    np.testing.assert_allclose(config.to_nao(q), GRASP, atol=1e-12)
    assert ClosedChain(model).residual(q) < 1e-12  # the grasp closes the loop by construction
    base = build_model(config)
    extra = model.inertias[RIGHT_HAND_JOINT].mass - base.inertias[RIGHT_HAND_JOINT].mass
    assert extra == pytest.approx(0.2)
    grasped, q_object = suite_object(config, GRASP, 0.2, SIDES)
    np.testing.assert_array_equal(q_object, q)
    expected = box_object(base, q, 0.2, np.array(SIDES))
    np.testing.assert_allclose(grasped.com, expected.com)
    np.testing.assert_allclose(grasped.inertia_com, expected.inertia_com)


def test_no_mass_no_object(suite):
    config, _ = suite
    model, _ = grasped_suite_model(config, GRASP, 0.0, SIDES)
    assert model.inertias[RIGHT_HAND_JOINT].mass == pytest.approx(build_model(config).inertias[RIGHT_HAND_JOINT].mass)
    assert suite_object(config, GRASP, 0.0, SIDES)[0] is None


def test_the_controller_s_model_has_the_rotors_unless_told_otherwise(suite):
    config, _ = suite
    modelled = suite_dynamics(config, GRASP, 0.2, SIDES, armature_modelled=True)
    unmodelled = suite_dynamics(config, GRASP, 0.2, SIDES, armature_modelled=False)
    np.testing.assert_allclose(modelled.model.armature, config.armature)
    assert not unmodelled.model.armature.any()
    redundant = suite_redundant_dynamics(config, GRASP, 0.2, SIDES, modelled)
    np.testing.assert_array_equal(redundant.model.armature, modelled.model.armature)  # the same model, rotors included
