"""The LAPACK shortcuts of the hot paths (linalg.py) against numpy."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.closure.linalg import singular_values, solve

seeds = st.integers(0, 2**32 - 1)


@given(seed=seeds, n=st.integers(1, 10))
def test_solve_matches_numpy(seed, n):
    rng = np.random.default_rng(seed)
    a, b = rng.normal(size=(n, n)) + n * np.eye(n), rng.normal(size=(n, 3))
    x = solve(a, b)
    np.testing.assert_allclose(a @ x, b, atol=1e-10)
    np.testing.assert_allclose(x, np.linalg.solve(a, b), rtol=1e-10, atol=1e-12)


@given(seed=seeds, rows=st.integers(1, 8), cols=st.integers(1, 8))
def test_singular_values_match_numpy_largest_first(seed, rows, cols):
    m = np.random.default_rng(seed).normal(size=(rows, cols))
    sigma = singular_values(m)
    np.testing.assert_allclose(sigma, np.linalg.svd(m, compute_uv=False), rtol=1e-12, atol=1e-14)
    assert np.all(np.diff(sigma) <= 0)


def test_a_singular_matrix_is_refused():
    with pytest.raises(np.linalg.LinAlgError, match="singular matrix"):
        solve(np.array([[1.0, 2.0], [2.0, 4.0]]), np.ones(2))
