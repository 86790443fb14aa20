"""model/every_scheme_torques.py: Cramer over the minors of [N; g^T] gives every scheme's
torques as a solve of N_A^T tau_A = g would, det N_A as numpy's, and |det N_A| bounds
sigma_min(N_A) from below (N orthonormal)."""

from __future__ import annotations

import itertools

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_dynamics.model.every_scheme_torques import EverySchemeTorques, MinorTable

SIZES = st.sampled_from([(4, 2), (6, 3), (10, 4), (12, 6), (14, 8)])


def orthonormal(rng, samples, n, m):
    return np.linalg.qr(rng.normal(size=(samples, n, m)))[0]


@settings(max_examples=15, deadline=None)
@given(SIZES, st.integers(0, 2**32 - 1), st.integers(1, 30))
def test_the_torques_solve_every_schemes_equations(size, seed, samples):
    n, m = size
    rng = np.random.default_rng(seed)
    schemes = np.array(list(itertools.combinations(range(n), m)))
    picked = schemes[rng.choice(len(schemes), min(len(schemes), 40), replace=False)]
    basis, g = orthonormal(rng, samples, n, m), rng.normal(size=(samples, m))
    tau, det = EverySchemeTorques(n, m, picked, chunk=7)(basis, g)
    assert tau.shape == (len(picked), m, samples) and det.shape == (len(picked), samples)
    for k in range(samples):
        for s, scheme in enumerate(picked):
            rows = basis[k][scheme]
            sigmas = np.linalg.svd(rows, compute_uv=False)
            assert abs(det[s, k] - np.linalg.det(rows)) < 1e-12
            assert abs(det[s, k]) <= sigmas[-1] + 1e-12
            if sigmas[-1] > 1e-3:  # the solve's own error grows as 1 / sigma
                np.testing.assert_allclose(rows.T @ tau[s, :, k], g[k], atol=1e-9)


def test_the_minors_are_the_determinants_in_combination_order():
    rng = np.random.default_rng(1)
    n, m = 5, 3
    matrix = rng.normal(size=(2, n + 1, m))
    minors = MinorTable(n, m).minors(matrix).T
    expected = [
        [np.linalg.det(matrix[t][list(rows)]) for rows in itertools.combinations(range(n + 1), m)] for t in (0, 1)
    ]
    np.testing.assert_allclose(minors, expected, atol=1e-12)


def test_a_singular_scheme_has_a_zero_determinant():
    basis = np.zeros((1, 4, 2))
    basis[0, 0, 0] = basis[0, 1, 0] = np.sqrt(0.5)  # joints 0 and 1 move together, 2 alone, 3 never
    basis[0, 2, 1] = 1.0
    tau, det = EverySchemeTorques(4, 2, np.array([[0, 1], [0, 2], [2, 3]]))(basis, np.array([[1.0, 2.0]]))
    assert det[0, 0] == 0.0 and det[2, 0] == 0.0 and abs(det[1, 0]) > 0.5
    np.testing.assert_allclose(tau[1, :, 0], [np.sqrt(2.0), 2.0])


@settings(max_examples=15, deadline=None)
@given(SIZES, st.integers(0, 2**32 - 1), st.integers(1, 60))
def test_the_compiled_expansion_is_the_numpy_one(size, seed, samples):
    n, m = size
    rng = np.random.default_rng(seed)
    schemes = np.array(list(itertools.combinations(range(n), m)))
    picked = schemes[rng.choice(len(schemes), min(len(schemes), 60), replace=False)]
    basis, g = orthonormal(rng, samples, n, m), rng.normal(size=(samples, m))
    compiled = EverySchemeTorques(n, m, picked)(basis, g)
    reference = EverySchemeTorques(n, m, picked, chunk=9, numpy=True)(basis, g)
    for ours, theirs in zip(compiled, reference):
        assert ours.shape == theirs.shape
        np.testing.assert_allclose(ours, theirs, rtol=1e-12, atol=1e-13)
