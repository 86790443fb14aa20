"""The exact engine (sim/exact.py): motors clipped at their peak, passive joints free, the plant's own masses.

That a step is the driver's KKT integration (RK4 + projection) is tests/dynamics/test_plant.py's.
"""

from __future__ import annotations

import numpy as np
import pytest

from nao_coop_dynamics.model.objects import box_object
from nao_coop_dynamics.sim.exact import ExactPlant, exact_plant
from nao_coop_dynamics.sim.plant import PlantMismatch
from nao_coop_kinematics.model.model import build_model

GRASP_NAO = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]  # config/suite.yaml
ACTUATED = [0, 1, 2, 7]  # Table 2 no. 4


@pytest.fixture(scope="module")
def setup(config):
    q = config.from_nao(GRASP_NAO)
    return q, box_object(build_model(config), q, 0.2, np.array([0.1, 0.05, 0.05]))


def test_motors_apply_at_most_their_peak_and_passive_joints_nothing(config, setup):
    q, grasped = setup
    plant = exact_plant(config, q, grasped, ACTUATED)
    assert isinstance(plant, ExactPlant) and plant.engine == "exact"
    step = plant.step(10.0 * config.peak_torque, 0.001)
    expected = np.zeros(10)
    expected[ACTUATED] = config.peak_torque[ACTUATED]
    np.testing.assert_array_equal(step.tau, expected)
    assert step.residual < 1e-9 and plant.t == pytest.approx(0.001)
    np.testing.assert_array_equal(plant.q, step.q)


def test_a_scheme_switch_moves_the_live_motors(config, setup):
    q, grasped = setup
    plant = exact_plant(config, q, grasped, ACTUATED)
    plant.set_scheme([0, 2, 5, 9])
    assert plant.live.tolist() == [j in (0, 2, 5, 9) for j in range(10)] and np.array_equal(plant.passive, ~plant.live)
    assert not plant.step(np.ones(10), 0.001).tau[[1, 7]].any()


def test_the_plant_has_its_own_masses_and_the_rotors(config, setup):
    q, grasped = setup
    nominal = exact_plant(config, q, grasped, ACTUATED)
    heavier = exact_plant(config, q, grasped, ACTUATED, PlantMismatch(object_mass=0.4, link_mass_scale=2.0))
    assert heavier.model.inertias[1].mass == pytest.approx(2.0 * nominal.model.inertias[1].mass)
    np.testing.assert_allclose(nominal.model.armature, config.armature)
    assert not exact_plant(config, q, grasped, ACTUATED, armature=False).model.armature.any()


def test_a_free_step_is_damped_and_in_substeps(config, setup):
    q, grasped = setup
    plant = exact_plant(config, q, grasped, ACTUATED)
    plant.set_state(q, np.full(10, 0.1))
    step = plant.step_free(0.01, 0.05, 0.004)  # three substeps
    np.testing.assert_allclose(step.tau, -0.05 * step.qd)
    assert plant.t == pytest.approx(0.01) and step.residual < 1e-9
