"""The compiled kernel against the Python reference: same model, rates, CLIDM,
the study's paths, the control cycle and the direct dynamics, on random states and every
scheme (joint 10 actuated or not), near singularities too, to 1e-10 relative. The closure it
inherits is tested in tests/kinematics/test_closure_kernel.py."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

# tests/ is on sys.path (pytest's rootdir-relative import): the shared tolerances
from kinematics.tolerances import RTOL, close, close_sigma

from nao_coop_dynamics.control.control import computed_torque
from nao_coop_dynamics.kernel import Kernel
from nao_coop_dynamics.model.clidm import ClosedLoopDynamics, DynamicsStatus, PassiveFriction
from nao_coop_dynamics.model.direct import ClosedChainDynamics
from nao_coop_dynamics.model.objects import random_object
from nao_coop_dynamics.study.study import admissible_schemes
from nao_coop_dynamics.study.study_config import load_study_config
from nao_coop_dynamics.study.trajectory import PathEvaluator, random_case
from nao_coop_kinematics.closure.closure import ClosedChain, ClosureError, dependent_sigma
from nao_coop_kinematics.closure.sampling import random_grasp
from nao_coop_kinematics.model.model import GRASP_FRAME, LEFT_HAND_JOINT, RIGHT_HAND_JOINT, with_grasp
from nao_coop_kinematics.schemes import all_schemes, parse_mask

PATH_RTOL = 1e-9
SCHEMES = all_schemes()
seeds = st.integers(min_value=0, max_value=2**32 - 1)
schemes = st.sampled_from(SCHEMES)


def grasped(config, model, seed):
    rng = np.random.default_rng(seed)
    q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    return with_grasp(model, q, random_object(model, q, (0.05, 0.5), (0.03, 0.15), rng)), q, rng


@settings(max_examples=20, deadline=None)
@given(seed=seeds)
def test_both_sides_hold_the_same_model(config, model, seed):
    g, q, rng = grasped(config, model, seed)
    kernel = Kernel(g)
    assert kernel.native.nv == g.nv and kernel.native.nframes == g.nframes
    for joint in range(1, g.njoints):
        inertia = kernel.native.inertia(joint)
        assert inertia.mass == g.inertias[joint].mass
        np.testing.assert_array_equal(inertia.lever, g.inertias[joint].lever)
        np.testing.assert_array_equal(inertia.rotational, g.inertias[joint].inertia)
    qd, qdd = rng.normal(size=10), rng.normal(size=10)
    close(kernel.native.rnea(q, qd, qdd), pin.rnea(g, g.createData(), q, qd, qdd), rtol=1e-13)
    data = g.createData()
    pin.forwardKinematics(g, data, q)
    for frame in ("mdh_10", GRASP_FRAME, "mdh_3"):
        reference = pin.updateFramePlacement(g, data, g.getFrameId(frame)).homogeneous
        close(kernel.native.frame_placement(q, frame), reference, rtol=1e-14)


@settings(max_examples=60, deadline=None)
@given(seed=seeds, scheme=schemes, viscous=st.sampled_from([0.0, 0.3]), coulomb=st.sampled_from([0.0, 0.05]))
def test_clidm(config, model, seed, scheme, viscous, coulomb):
    g, q, rng = grasped(config, model, seed)
    friction = PassiveFriction(viscous=viscous, coulomb=coulomb)
    dynamics, kernel = ClosedLoopDynamics(g, friction=friction), Kernel(g)
    qd_act, qdd_act = rng.normal(size=4), rng.normal(size=4)
    try:  # the rates by closure: the kernel's are tested in tests/kinematics/test_closure_kernel.py
        qd = dynamics.chain.velocities(q, scheme, qd_act)
        qdd = dynamics.chain.accelerations(q, qd, scheme, qdd_act)
    except ClosureError:
        return
    reference = dynamics.inverse(q, qd, qdd, scheme)
    compiled = kernel.inverse(q, qd, qdd, scheme, friction=friction)
    assert compiled.status == reference.status
    close(compiled.tau, reference.tau)
    close(compiled.gamma_tree, reference.gamma_tree)
    close_sigma(compiled.min_sigma, reference.min_sigma)


def near_singular_states(config, model, count=12, draws=40):
    """(model, q, scheme) with the smallest sigma among random grasps x the 210 schemes."""
    found = []
    for seed in range(draws):
        g, q, _ = grasped(config, model, 1000 + seed)
        constraint = ClosedChain(g).constraint_jacobian(q)
        for scheme in SCHEMES:
            found.append((dependent_sigma(constraint, scheme.dependent), seed, scheme))
    found.sort(key=lambda item: item[0])
    return [(grasped(config, model, 1000 + seed)[:2], scheme, sigma) for sigma, seed, scheme in found[:count]]


def test_clidm_near_singularities(config, model):
    states = near_singular_states(config, model)
    assert states[0][2] < 1e-2  # the search found states close to a singularity
    rng = np.random.default_rng(0)
    for (g, q), scheme, sigma in states:
        dynamics, kernel = ClosedLoopDynamics(g), Kernel(g)
        close_sigma(kernel.sigma(q, scheme), sigma)
        qd, qdd = rng.normal(size=10), rng.normal(size=10)
        reference = dynamics.inverse(q, qd, qdd, scheme)
        compiled = kernel.inverse(q, qd, qdd, scheme)
        assert compiled.status == reference.status
        if sigma == 0.0:  # exactly singular (an inadmissible scheme; the CPU's SVD may give 0 or 1e-17)
            assert reference.status is DynamicsStatus.SINGULAR
            continue
        # rounding grows as 1/sigma on both sides
        close(compiled.tau, reference.tau, rtol=RTOL * max(1.0, 1e-3 / sigma))


@pytest.fixture(scope="module")
def evaluator(config):
    study = load_study_config()
    return PathEvaluator(
        None,
        config.lower_mdh,
        config.upper_mdh,
        config.peak_torque,
        config.nominal_torque,
        config.speed_limit,
        friction=PassiveFriction(viscous=0.1, coulomb=0.01),
        near_singular_sigma=study.near_singular_sigma,
        branch_jump=study.branch_jump,
    )


@pytest.mark.parametrize("seed", range(3))
def test_study_paths_every_admissible_scheme(config, model, evaluator, seed):
    evaluator.base_model = model
    study = load_study_config()
    admissible = admissible_schemes(model, config)
    case = random_case(
        model,
        config.lower_mdh,
        config.upper_mdh,
        admissible,
        study.mass_range,
        study.side_range,
        study.end_spread,
        np.random.default_rng([7, seed]),
        index=seed,
    )
    kernel = evaluator.kernel(case)
    grasped_model = evaluator.grasped_model(case)
    statuses = set()
    for scheme in admissible:
        reference = evaluator.evaluate_reference(case, scheme, 1.0, 40, model=grasped_model, keep_samples=True)
        compiled = evaluator.evaluate(case, scheme, 1.0, 40, kernel=kernel, keep_samples=True)
        statuses.add(reference.status)
        assert (compiled.status, compiled.flags, compiled.reason) == (
            reference.status,
            reference.flags,
            reference.reason,
        )
        # along a path both sides stop their Newton solves anywhere below the residual
        # tolerance (1e-12), so the states agree to about 1e-12 / sigma: issue 11's 1e-9
        # relative at sigma >= 1e-3, growing as 1/sigma below
        rtol = PATH_RTOL * max(1.0, 1e-3 / reference.min_sigma) if reference.min_sigma > 0 else PATH_RTOL
        close(compiled.min_sigma, reference.min_sigma, rtol=rtol)
        for name in ("eta", "max_torque_ratio"):
            close(getattr(compiled, name), getattr(reference, name), rtol=rtol)
        for name in ("peak_exceeded", "nominal_exceeded", "speed_exceeded"):
            assert getattr(compiled, name) == getattr(reference, name)
        if reference.status == "ok":
            for name in ("q", "qd", "qdd", "tau"):
                close(getattr(compiled, name), getattr(reference, name), rtol=rtol)
    assert "ok" in statuses


@settings(max_examples=40, deadline=None)
@given(seed=seeds, scheme=schemes)
def test_control_cycle(config, model, seed, scheme):
    g, q, rng = grasped(config, model, seed)
    dynamics, kernel = ClosedLoopDynamics(g), Kernel(g)
    qd = rng.normal(size=10)
    q_ref, qd_ref, qdd_ref = q + rng.normal(scale=0.05, size=10), rng.normal(size=10), rng.normal(size=10)
    peak = config.peak_torque
    reference = computed_torque(dynamics, scheme, q, qd, q_ref, qd_ref, qdd_ref, 100.0, 20.0, peak)
    compiled = kernel.control_cycle(q, qd, q_ref, qd_ref, qdd_ref, scheme, 100.0, 20.0, peak)
    assert compiled.status == reference.status
    close(compiled.tau, reference.tau, scale=float(np.abs(peak).max()))
    np.testing.assert_array_equal(compiled.saturated, reference.saturated)
    close(compiled.tracking_error, reference.tracking_error)
    # torques added to the tree's (a friction feed-forward): the same projection, and linear in them
    extra = rng.normal(scale=0.05, size=10)
    with_extra = computed_torque(dynamics, scheme, q, qd, q_ref, qd_ref, qdd_ref, 100.0, 20.0, peak, extra)
    compiled_extra = kernel.control_cycle(q, qd, q_ref, qd_ref, qdd_ref, scheme, 100.0, 20.0, peak, gamma_extra=extra)
    assert compiled_extra.status == with_extra.status
    close(compiled_extra.tau, with_extra.tau, scale=float(np.abs(peak).max()))
    if reference.status != "singular" and not (reference.saturated.any() or with_extra.saturated.any()):
        w = -np.linalg.solve(
            dynamics.chain.constraint_jacobian(q)[:, scheme.dependent],
            dynamics.chain.constraint_jacobian(q)[:, scheme.actuated],
        )
        projected = extra[scheme.actuated] + w.T @ extra[scheme.dependent]  # eq. 47 applied to the extra alone
        close(with_extra.tau[scheme.actuated] - reference.tau[scheme.actuated], projected, scale=1.0)


@settings(max_examples=30, deadline=None)
@given(seed=seeds, scheme=schemes)
def test_direct_dynamics_and_integrator(config, model, seed, scheme):
    g, q, rng = grasped(config, model, seed)
    passive = np.ones(10, bool)
    passive[scheme.actuated] = False
    friction = PassiveFriction(viscous=0.2, coulomb=0.02)
    direct, kernel = ClosedChainDynamics(g, friction=friction, passive=passive), Kernel(g)
    constraint = direct.chain.constraint_jacobian(q)
    qd = rng.normal(size=10)
    qd -= constraint.T @ np.linalg.solve(constraint @ constraint.T, constraint @ qd)  # onto null(J_s)
    tau = np.zeros(10)
    tau[scheme.actuated] = rng.normal(size=4)
    reference = direct.accelerations(q, qd, tau)
    qdd, force = kernel.accelerations(q, qd, tau, passive, friction)
    close(qdd, reference.qdd)
    close(force, reference.constraint_force)
    # the KKT at several states in one call
    states = np.vstack([q, q, q]), np.vstack([qd, 0.5 * qd, np.zeros(10)]), np.vstack([tau, -tau, tau])
    by_path = kernel.accelerations_path(*states, passive, friction)
    for k in range(3):
        close(by_path[k], direct.accelerations(states[0][k], states[1][k], states[2][k]).qdd)
    q_ref, qd_ref, residual_ref = direct.step(q, qd, tau, 0.002)
    q_k, qd_k, residual = kernel.step(q, qd, tau, 0.002, passive, friction)
    close(q_k, q_ref, scale=1.0)
    close(qd_k, qd_ref)
    assert residual < 1e-12 and residual_ref < 1e-12


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_the_kkt_equals_pinocchios_constraint_dynamics(config, model, seed):
    """The kernel's KKT and Pinocchio's own closed-loop algorithm (constraintDynamics, a 6-D rigid
    constraint frame 10 = frame 11, from Python) agree at a closed state, to rounding."""
    g, q, rng = grasped(config, model, seed)
    direct, kernel = ClosedChainDynamics(g), Kernel(g)
    constraint = direct.chain.constraint_jacobian(q)
    qd = rng.normal(size=10)
    qd -= constraint.T @ np.linalg.solve(constraint @ constraint.T, constraint @ qd)  # onto null(J_s)
    tau = rng.normal(size=10)
    grasp = g.frames[g.getFrameId(GRASP_FRAME)]
    rigid = pin.RigidConstraintModel(
        pin.ContactType.CONTACT_6D,
        g,
        LEFT_HAND_JOINT,
        pin.SE3.Identity(),
        RIGHT_HAND_JOINT,
        grasp.placement,
        pin.ReferenceFrame.LOCAL,
    )
    models, datas = pin.StdVec_RigidConstraintModel(), pin.StdVec_RigidConstraintData()
    models.append(rigid)
    datas.append(rigid.createData())
    data = g.createData()
    pin.initConstraintDynamics(g, data, models, datas)
    pinocchio_qdd = pin.constraintDynamics(g, data, q, qd, tau, models, datas, pin.ProximalSettings(1e-13, 1e-8, 20))
    close(kernel.accelerations_path(q[None], qd[None], tau[None])[0], pinocchio_qdd, rtol=1e-7)


def test_bad_input_is_one_clear_error(config, model):
    g, q, _ = grasped(config, model, 3)
    kernel = Kernel(g)
    with pytest.raises(ValueError, match="q_act: expected 4 values"):
        kernel.solve_positions(parse_mask("10100-10001"), np.zeros(3), q)  # sizes: checked in C++
    with pytest.raises(ValueError, match="mdh_11"):
        Kernel(model)
    states = np.zeros((2, 10))
    with pytest.raises(ValueError, match="same number of states"):
        kernel.accelerations_path(states, states[:1], states)
    with pytest.raises(ValueError, match="same number of samples"):
        kernel.inverse_path(states, states[:1], states, parse_mask("10100-10001"))


@settings(max_examples=15, deadline=None)
@given(seed=seeds, scheme=schemes)
def test_the_clidm_of_a_whole_path_in_one_call(config, model, seed, scheme):
    g, q, rng = grasped(config, model, seed)
    dynamics, kernel = ClosedLoopDynamics(g), Kernel(g)
    rows = []
    for _ in range(4):
        try:
            qd, qdd, _ = dynamics.inverse_from_actuated(q, rng.normal(size=4), rng.normal(size=4), scheme)
        except ClosureError:
            return  # singular for this scheme at this grasp
        rows.append((qd, qdd))
    qs = np.repeat(q[None], 4, 0)
    tau, status, sigma = kernel.inverse_path(qs, np.array([r[0] for r in rows]), np.array([r[1] for r in rows]), scheme)
    for k, (qd, qdd) in enumerate(rows):
        reference = dynamics.inverse(q, qd, qdd, scheme)
        assert status[k] == reference.status
        close(tau[k], reference.tau)
        close_sigma(sigma[k], reference.min_sigma)
