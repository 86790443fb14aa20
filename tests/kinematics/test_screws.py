"""Screw theory against the paper's hand-derived formulas (eq. 24-27), mobility, motion types."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.analysis.mobility import dof_from_constraint_jacobian, nao_closed_chain_cgk
from nao_coop_kinematics.analysis.screws import (
    DELTA,
    constraint_force_geometry,
    motion_type,
    rank,
    screw_system,
    zero_pitch,
)
from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.closure.sampling import random_grasp
from nao_coop_kinematics.model.model import with_grasp

seeds = st.integers(min_value=0, max_value=2**32 - 1)


def system_at(config, model, seed):
    q = random_grasp(config.lower_mdh, config.upper_mdh, np.random.default_rng(seed))
    chain = ClosedChain(with_grasp(model, q, None))
    axes, points, named, origin = chain.joint_axes(q)
    return chain, q, screw_system(axes, points, origin, named)


def same_span(a, b):
    return rank(np.hstack([a, b])) == rank(a) == rank(b)


@settings(max_examples=40, deadline=None)
@given(seed=seeds)
def test_mobility_is_four(config, model, seed):
    chain, q, _ = system_at(config, model, seed)
    assert dof_from_constraint_jacobian(chain.constraint_jacobian(q)) == 4
    assert nao_closed_chain_cgk() == 4


@settings(max_examples=40, deadline=None)
@given(seed=seeds)
def test_constraint_wrenches_are_the_forces_along_AB_eq_24_25(config, model, seed):
    _, _, system = system_at(config, model, seed)
    p = system.points
    for arm, (a, b) in enumerate((("A1", "B1"), ("A2", "B2"))):
        computed = system.constraint_wrenches(arm)
        assert computed.shape[1] == 1
        paper = zero_pitch(p[b] - p[a], p[b])[:, None]
        assert same_span(computed, paper)
        # reciprocal to every twist of its arm (eq. 19)
        np.testing.assert_allclose((DELTA @ computed).T @ system.arm_twists(arm), 0.0, atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(seed=seeds)
def test_actuation_wrenches_agree_with_eq_27_modulo_the_constraint_wrench(config, model, seed):
    _, _, system = system_at(config, model, seed)
    s = system.twists[:3]
    a1, b1 = system.points["A1"], system.points["B1"]
    constraint = system.constraint_wrenches(0)
    # u_1 through B1 parallel to s_2; u_2 through B1 parallel to s_1 (eq. 27a)
    for joint, parallel_to in ((0, 1), (1, 0)):
        paper = zero_pitch(s[:, parallel_to], b1)[:, None]
        computed = system.actuation_wrench(joint)[:, None]
        assert same_span(np.hstack([computed, constraint]), np.hstack([paper, constraint]))
    # u_3: the line of planes P45 (through B1) and P12 (through A1), eq. 27b
    n12, n45 = np.cross(s[:, 0], s[:, 1]), np.cross(s[:, 3], s[:, 4])
    direction = np.cross(n12, n45)
    # a point on both planes: solve n12.x = n12.a1, n45.x = n45.b1, direction.x = 0
    point = np.linalg.solve(np.array([n12, n45, direction]), [n12 @ a1, n45 @ b1, 0.0])
    paper = zero_pitch(direction, point)[:, None]
    computed = system.actuation_wrench(2)[:, None]
    assert same_span(np.hstack([computed, constraint]), np.hstack([paper, constraint]))


def test_motion_type_from_constraint_force_geometry():
    x, y, z = np.eye(3)
    parallel = np.column_stack([zero_pitch(z, x), zero_pitch(z, -x)])
    intersecting = np.column_stack([zero_pitch(z, x), zero_pitch(y, x)])
    skew = np.column_stack([zero_pitch(z, x), zero_pitch(y, -x)])
    from nao_coop_kinematics.analysis.screws import reciprocal

    assert constraint_force_geometry(parallel) == "parallel"
    assert motion_type(reciprocal(parallel)) == "2T2R"
    assert constraint_force_geometry(intersecting) == "intersecting"
    assert motion_type(reciprocal(intersecting)) == "1T3R"
    assert constraint_force_geometry(skew) == "skew"
    assert motion_type(reciprocal(skew)) == "1T3R"
    # constraint singularity (eq. 41-43): both constraint forces on one line through B1 and
    # B2, plus the forces of the two arm singularities through B1 and B2: a 3-system
    same_line = np.column_stack([zero_pitch(z, np.zeros(3)), zero_pitch(z, np.zeros(3))])
    parallel_extra = np.column_stack([same_line, zero_pitch(x, z), zero_pitch(x, -z)])
    assert rank(parallel_extra) == 3
    assert motion_type(reciprocal(parallel_extra)) == "1T2R"
    assert motion_type(reciprocal(np.column_stack([same_line, zero_pitch(x, z), zero_pitch(y, -z)]))) == "0T3R"
