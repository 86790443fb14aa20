"""model/pair_dynamics.py across the shipped robots: N_A^T tau_A = N^T Gamma, the power of the
motors equals the tree's on every closed motion, the passive joints carry no torque, and a
singular N_A gives no finite torque."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kinematics.robots import SHIPPED, pair

from nao_coop_dynamics.model.clidm import DynamicsStatus
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_kinematics.analysis.pair_census import pair_census

ROBOTS = [name for name in SHIPPED if name != "nao_t14"]


def closed_motion(name: str, seed: int):
    p = pair(name)
    rng = np.random.default_rng(seed)
    q = rng.uniform(p.lower, p.upper)
    dynamics = PairDynamics(p, p.with_grasp(q))
    m = p.n - 6
    basis = dynamics.basis(q, m)
    return p, dynamics, q, basis @ rng.normal(size=m), rng.normal(size=p.n), basis, rng


@settings(max_examples=30)
@given(st.sampled_from(ROBOTS), st.integers(0, 2**32 - 1))
def test_the_motors_power_is_the_trees_on_a_closed_motion(name, seed):
    p, dynamics, q, qd, qdd, basis, rng = closed_motion(name, seed)
    actuated = tuple(sorted(rng.choice(p.n, basis.shape[1], replace=False)))
    result = dynamics.inverse(q, qd, qdd, actuated)
    if result.status == DynamicsStatus.SINGULAR:
        assert np.isnan(result.tau[list(actuated)]).all()
        return
    passive = [j for j in range(p.n) if j not in actuated]
    assert np.all(result.tau[passive] == 0.0)
    np.testing.assert_allclose(basis[list(actuated)].T @ result.tau[list(actuated)], basis.T @ result.gamma, atol=1e-8)
    scale = np.abs(result.gamma).max() * np.abs(qd).max() + 1.0
    assert result.tau @ qd == pytest.approx(result.gamma @ qd, abs=1e-9 * scale / max(result.sigma, 1e-3))


def test_an_inadmissible_scheme_has_no_finite_torque():
    p = pair("so101_pair")
    (bad,) = [v.actuated for v in pair_census(p).verdicts if not v.admissible]
    _, dynamics, q, qd, qdd, _, _ = closed_motion("so101_pair", 3)
    result = dynamics.inverse(q, qd, qdd, bad)
    assert result.status == DynamicsStatus.SINGULAR and np.isnan(result.tau[list(bad)]).all()


@pytest.mark.parametrize("name", ROBOTS)
def test_gravity_alone_is_held_by_every_admissible_scheme_tried(name):
    """At rest, the motors hold the weight: the tree's gravity torques projected, finite."""
    p, dynamics, q, _, _, basis, _ = closed_motion(name, 11)
    zero = np.zeros(p.n)
    verdicts = [v for v in pair_census(p).verdicts if v.admissible][:: max(1, len(pair_census(p).verdicts) // 20)]
    for verdict in verdicts:
        result = dynamics.inverse(q, zero, zero, verdict.actuated)
        if result.status != DynamicsStatus.SINGULAR:
            assert np.isfinite(result.tau).all()
            np.testing.assert_allclose(
                basis[list(verdict.actuated)].T @ result.tau[list(verdict.actuated)], basis.T @ result.gamma, atol=1e-8
            )


@settings(max_examples=15)
@given(st.integers(0, 2**32 - 1))
def test_nao_from_its_urdf_has_the_mdh_models_torques(seed):
    """nao_t14_urdf (the generated URDF, NAO's angles and link frames) and the paper's MDH model
    (model/clidm.py's Gamma_act + W^T Gamma_dep) give the same torques for the same object, at
    the same closed state, under every scheme tried: tau_nao = sign * tau_mdh."""
    from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
    from nao_coop_dynamics.model.objects import random_object
    from nao_coop_kinematics.closure.sampling import random_grasp
    from nao_coop_kinematics.model.config_io import load_robot_config
    from nao_coop_kinematics.model.model import build_model, with_grasp
    from nao_coop_kinematics.schemes import Scheme

    config = load_robot_config()
    if config.inertia_source != "nao_urdf":
        pytest.skip("the generated URDF carries NAO's inertial data; the config uses another source")
    p = pair("nao_t14_urdf")
    assert list(p.joint_names) == list(config.joint_names)
    rng = np.random.default_rng(seed)
    model = build_model(config)
    q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    grasped = random_object(model, q, (0.05, 0.5), (0.03, 0.15), rng)
    mdh = ClosedLoopDynamics(with_grasp(model, q, grasped))
    # the same body, moved from MDH frame 5 to the URDF's first tip joint frame through the world
    data, q_nao = model.createData(), config.to_nao(q)
    pin.forwardKinematics(model, data, q)
    in_world = data.oMi[5].act(grasped.as_pinocchio())
    urdf_data = p.bare.createData()
    pin.forwardKinematics(p.bare, urdf_data, p.to_pinocchio(q_nao))
    tip_joint = p.bare.frames[p.tip_frames[0]].parentJoint
    body = (urdf_data.oMi[tip_joint].actInv(in_world), pin.SE3.Identity())
    urdf = PairDynamics(p, p.with_grasp(q_nao, body))
    sign = config.nao_sign
    qd_nao = urdf.basis(q_nao, 4) @ rng.normal(size=4)  # a closed motion
    qdd_nao = rng.normal(size=10)
    compared = 0
    for actuated in [(0, 2, 5, 9), (0, 1, 2, 7), (1, 3, 6, 8)]:
        ours = urdf.inverse(q_nao, qd_nao, qdd_nao, actuated)
        theirs = mdh.inverse(q, sign * qd_nao, sign * qdd_nao, Scheme(actuated))
        if ours.status == DynamicsStatus.SINGULAR or not np.isfinite(theirs.tau).all():
            continue
        scale = 1e-9 * max(1.0, np.abs(theirs.tau).max()) / max(ours.sigma, 1e-3)
        np.testing.assert_allclose(ours.tau, sign * theirs.tau, atol=scale)
        compared += 1
    assert compared >= 1  # three admissible schemes are singular together on a set of measure zero
