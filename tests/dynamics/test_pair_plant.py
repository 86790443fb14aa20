"""sim/mujoco/pair_plant.py: the MuJoCo plant of a described pair is closed where Pinocchio's
model is, its accelerations are the exact closed-chain dynamics' (model/pair_direct_dynamics.py)
within the soft weld's give, only the actuated joints take torque, and a bad period is refused."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from kinematics.robots import pair

from nao_coop_dynamics.model.pair_direct_dynamics import PairDirectDynamics
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_dynamics.sim.mujoco.mujoco_io import load_mujoco_settings
from nao_coop_dynamics.sim.mujoco.pair_plant import PairMujocoPlant
from nao_coop_kinematics.closure.pair_closure import closed_initial

# the soft weld lets a share of the constraint's acceleration through (MuJoCo's impedance),
# the more the lighter the arms: measured 5-11 % for two SO-101s (unit torques on links of
# grams give 900 rad/s^2), 0.3-0.5 % for Baxter and two UR5s; the tracking tests are the
# closed-loop check (tests/dynamics/test_pair_tracking.py)
GIVE = {"so101_pair": 0.15, "baxter": 0.02, "ur5_pair": 0.02}


@pytest.mark.parametrize("name", sorted(GIVE))
def test_the_plant_moves_as_the_exact_closed_chain(name):
    p = closed_initial(pair(name))
    rng = np.random.default_rng(4)
    m = p.n - 6
    q = p.q_initial
    qd = PairDynamics(p).basis(q, m) @ rng.normal(size=m)
    actuated = tuple(sorted(rng.choice(p.n, m, replace=False)))
    tau = np.zeros(p.n)
    tau[list(actuated)] = rng.normal(size=m)
    plant = PairMujocoPlant(p, p.model, actuated, load_mujoco_settings())
    plant.set_state(q, qd)
    assert plant.residual() < 1e-12
    np.testing.assert_allclose(plant.q, q)
    np.testing.assert_allclose(plant.qd, qd)
    plant.data.qfrc_applied[plant.dofs] = tau
    mujoco.mj_forward(plant.model, plant.data)
    exact = PairDirectDynamics(p).accelerations(q, qd, tau).qdd
    got = plant.data.qacc[plant.dofs]
    assert np.abs(got - exact).max() <= GIVE[name] * np.abs(exact).max()


def test_only_the_actuated_joints_take_torque_and_a_bad_period_is_refused():
    p = closed_initial(pair("so101_pair"))
    plant = PairMujocoPlant(p, p.model, (2, 3, 4, 8), load_mujoco_settings())
    plant.set_state(p.q_initial, np.zeros(p.n))
    step = plant.step(np.ones(p.n), 0.01)
    assert np.array_equal(np.flatnonzero(step.tau), [2, 3, 4, 8]) and step.residual < 1e-3
    assert plant.t == pytest.approx(0.01)
    for dt in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="dt must be positive"):
            plant.step(np.zeros(p.n), dt)
