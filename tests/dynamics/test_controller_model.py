"""The controller's model (controller_model.py): the rotor inertia on the mass matrix's diagonal, once."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from nao_coop_dynamics.model.clidm import PassiveFriction
from nao_coop_dynamics.model.controller_model import controller_dynamics, with_armature
from nao_coop_kinematics.model.model import with_grasp

from .strategies import ADMISSIBLE, random_regular_state


def test_the_armature_adds_to_the_mass_matrix_diagonal_only(config, model):
    q = np.random.default_rng(0).uniform(config.lower_mdh, config.upper_mdh)
    armature = np.linspace(0.001, 0.01, 10)
    with_rotors = with_armature(model, armature)
    mass = pin.crba(model, model.createData(), q)
    mass_rotors = pin.crba(with_rotors, with_rotors.createData(), q)
    np.testing.assert_allclose(np.triu(mass_rotors - mass), np.diag(armature), atol=1e-14)
    np.testing.assert_array_equal(model.armature, np.zeros(10))  # the original is unchanged


@pytest.mark.parametrize("armature", [np.ones(9), -np.ones(10)])
def test_a_bad_armature_is_refused(model, armature):
    with pytest.raises(ValueError, match="armature must be 10 values >= 0"):
        with_armature(model, armature)


def test_the_controller_s_torques_carry_the_rotor_inertia_of_the_motion(config, model):
    state = random_regular_state(config, model, 5, ADMISSIBLE[1])
    assert state is not None
    grasped, _, scheme, q, qd, qdd, _ = state
    modelled = controller_dynamics(config, grasped).inverse(q, qd, qdd, scheme)
    unmodelled = controller_dynamics(config, grasped, armature_modelled=False).inverse(q, qd, qdd, scheme)
    # the armature torques armature * qdd of all 10 joints, mapped onto the 4 motors
    rotors = config.armature * qdd
    assert not np.allclose(modelled.tau, unmodelled.tau)
    # power balance (the closure's forces do no work on a closed motion): the motors supply the rotors' power
    assert np.dot(modelled.tau - unmodelled.tau, qd) == pytest.approx(np.dot(rotors, qd), rel=1e-8)


def test_the_friction_is_passed_on(config, model):
    friction = PassiveFriction(viscous=0.02)
    assert controller_dynamics(config, with_grasp(model, np.zeros(10), None), friction=friction).friction == friction
