"""Mobility (mobility.py): by the rank of the constraint Jacobian and by counting."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.analysis.mobility import (
    chebychev_grubler_kutzbach,
    dof_from_constraint_jacobian,
    nao_closed_chain_cgk,
)


@given(seed=st.integers(0, 2**32 - 1), rank=st.integers(0, 6), cols=st.integers(6, 12))
def test_dof_is_columns_minus_rank(seed, rank, cols):
    rng = np.random.default_rng(seed)
    jacobian = rng.normal(size=(6, rank)) @ rng.normal(size=(rank, cols))
    assert dof_from_constraint_jacobian(jacobian) == cols - rank


def test_rounding_noise_is_not_rank():
    jacobian = np.zeros((6, 10))
    jacobian[0, 0] = 1.0
    jacobian[1, 1] = 1e-14  # far below tol relative to the largest singular value
    assert dof_from_constraint_jacobian(jacobian) == 9


def test_counting():
    assert chebychev_grubler_kutzbach(1, [1]) == 1  # one link on one revolute joint
    assert chebychev_grubler_kutzbach(3, [1, 1, 1, 1], space=3) == 1  # the planar four-bar
    assert chebychev_grubler_kutzbach(5, [1] * 6) == 0  # the general spatial 6R loop is rigid
    assert nao_closed_chain_cgk() == 4  # the paper's 4 degrees of freedom
