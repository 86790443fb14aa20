"""The plant of an engine by name (sim/engines.py): the exact or the MuJoCo plant, or one clear line."""

from __future__ import annotations

import numpy as np
import pytest

from nao_coop_dynamics.model.objects import box_object
from nao_coop_dynamics.sim.engines import make_plant
from nao_coop_dynamics.sim.mujoco.mujoco_io import load_mujoco_settings
from nao_coop_dynamics.sim.plant import ENGINES
from nao_coop_kinematics.model.model import build_model

GRASP_NAO = [0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]  # config/suite.yaml
ACTUATED = [0, 1, 2, 7]


@pytest.mark.parametrize("engine", ENGINES)
def test_each_engine_by_its_name_starts_at_the_grasp(config, engine):
    q = config.from_nao(GRASP_NAO)
    grasped = box_object(build_model(config), q, 0.2, np.array([0.1, 0.05, 0.05]))
    options = {"settings": load_mujoco_settings()} if engine == "mujoco" else {}
    plant = make_plant(engine, config, q, grasped, ACTUATED, **options)
    assert plant.engine == engine
    np.testing.assert_allclose(plant.q, q, atol=1e-9)
    assert plant.live.tolist() == [j in ACTUATED for j in range(10)]


def test_an_unknown_engine_is_one_line(config):
    with pytest.raises(ValueError, match="engine must be one of exact, mujoco, got 'bullet'"):
        make_plant("bullet", config, np.zeros(10), None, ACTUATED)
