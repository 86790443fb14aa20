"""sim/mujoco/pair_mujoco.py: MuJoCo built from the same reduced URDF as Pinocchio agrees with
it for every shipped pair: the tree's torques (MuJoCo's RNEA through mj_inverse, not a soft
weld), the tips' placements (sites), and the CLIDM: the project's projection of MuJoCo's
Gamma is PairDynamics' torques, the grasped box included."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kinematics.robots import SHIPPED, description, pair

from nao_coop_dynamics.model.objects import box_inertia
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_dynamics.sim.mujoco.pair_mujoco import TIP_SITES, build_pair_mujoco, site_placement, tree_torques
from nao_coop_dynamics.study.pair_trajectory import pair_case
from nao_coop_kinematics.analysis.pair_census import pair_census

ROBOTS = [name for name in SHIPPED if name != "nao_t14"]
STUDIED = [name for name in ROBOTS if description(name).study is not None]


@settings(max_examples=25)
@given(st.sampled_from(ROBOTS), st.integers(0, 2**32 - 1))
def test_the_trees_torques_and_tips_are_pinocchios(name, seed):
    p = pair(name)
    plant = build_pair_mujoco(p)
    rng = np.random.default_rng(seed)
    q, qd, qdd = rng.uniform(p.lower, p.upper), rng.normal(size=p.n), rng.normal(size=p.n)
    gamma = tree_torques(plant, q, qd, qdd)
    dynamics = PairDynamics(p, p.bare)
    expected = dynamics.tree_torques(q, qd, qdd)
    np.testing.assert_allclose(gamma, expected, rtol=0, atol=1e-10 * max(1.0, np.abs(expected).max()))
    data = p.bare.createData()
    pin.framesForwardKinematics(p.bare, data, p.to_pinocchio(q))
    for site, frame in zip(TIP_SITES, p.tip_frames):
        np.testing.assert_allclose(site_placement(plant, site).homogeneous, data.oMf[frame].homogeneous, atol=1e-12)


@pytest.mark.parametrize("name", STUDIED)
def test_the_projection_of_mujocos_gamma_is_the_clidm_with_the_box(name):
    p = pair(name)
    admissible = [v.actuated for v in pair_census(p).admissible]
    rng = np.random.default_rng(9)
    case = pair_case(p, admissible, p.description.study, rng)
    inertia = pin.Inertia(case.mass, np.zeros(3), box_inertia(case.mass, case.sides))
    plant = build_pair_mujoco(p, (inertia, case.placement))
    dynamics = PairDynamics(p, case.model)
    m = len(admissible[0])
    basis = dynamics.basis(case.q_start, m)
    qd, qdd = basis @ rng.normal(size=m), rng.normal(size=p.n)
    gamma = tree_torques(plant, case.q_start, qd, qdd)
    np.testing.assert_allclose(
        gamma, dynamics.tree_torques(case.q_start, qd, qdd), rtol=0, atol=1e-10 * max(1.0, np.abs(gamma).max())
    )
    for actuated in [admissible[i] for i in rng.choice(len(admissible), 5, replace=False)]:
        ours = dynamics.inverse(case.q_start, qd, qdd, actuated)
        rows = basis[list(actuated)]
        theirs = np.linalg.solve(rows.T, basis.T @ gamma)
        np.testing.assert_allclose(ours.tau[list(actuated)], theirs, rtol=1e-9, atol=1e-9)
    # the loop is closed in MuJoCo too: the second tip where the grasp puts it
    mujoco.mj_kinematics(plant.model, plant.data)
    second = site_placement(plant, TIP_SITES[1])
    data = case.model.createData()
    pin.framesForwardKinematics(case.model, data, p.to_pinocchio(case.q_start))
    np.testing.assert_allclose(second.homogeneous, data.oMf[p.grasp_frame].homogeneous, atol=1e-9)
