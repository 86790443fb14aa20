"""Every scheme's motor torques at once, on one motion, by Cramer's rule over the minors of one
matrix: the shared-motion study's kernel (study/pair_study.py).

For a motion basis N (n x m, orthonormal columns) and g = N^T Gamma, scheme A's torques solve
N_A^T tau_A = g (model/pair_dynamics.py). By Cramer's rule

    tau_A,i = det(N_A with its row i replaced by g^T) / det(N_A),

and both determinants are m x m minors of the one (n+1) x m matrix [N; g^T]. All C(n+1, m) of
its minors are built column by column by Laplace expansion along the last column, for every
sample at once: sum_k k C(n+1, k) products per sample (about 150,000 for two 7-joint arms)
instead of C(n, m) LU factorisations (3003 of them, each a LAPACK call from numpy).

Since N's columns are orthonormal, every singular value of N_A is at most 1, so
|det N_A| <= sigma_min(N_A): a scheme whose |det| is above the singularity threshold is
regular without an SVD; only the others are checked with one.

:class:`EverySchemeTorques` runs the expansion compiled (``nao_coop_native.scheme_torques``, the
same tables and order, sample by sample so that a level stays in the cache: about 10x faster
for Baxter, and two study workers no longer halve each other's speed on memory); ``numpy``
selects the readable version here, its reference (tests/dynamics/test_every_scheme_torques.py).
"""

from __future__ import annotations

import itertools

import numpy as np


class MinorTable:
    """The index tables of the column-by-column expansion for (n+1) x m matrices.

    Args:
        n: the joints (rows of N); the matrix has a row more, g's.
        m: the columns (the mobility).
    """

    def __init__(self, n: int, m: int):
        self.n, self.m = n, m
        self.levels: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []  # (rows, sub-minor index, sign)
        previous = {(r,): r for r in range(n + 1)}
        for k in range(2, m + 1):
            subsets = list(itertools.combinations(range(n + 1), k))
            rows = np.array(subsets)
            sub = np.array([[previous[s[:j] + s[j + 1 :]] for j in range(k)] for s in subsets])
            # the cofactor sign of entry (j, k-1) of a k x k matrix
            sign = np.array([(-1.0) ** (j + k - 1) for j in range(k)])
            self.levels.append((rows, sub, sign))
            previous = {s: i for i, s in enumerate(subsets)}
        self.index = previous  # an m-subset of rows -> its minor's column in :meth:`minors`

    def minors(self, matrix: np.ndarray) -> np.ndarray:
        """All m x m minors of ``matrix`` ((T, n+1, m): T matrices), shape (C(n+1, m), T) with
        the samples innermost, ordered as itertools.combinations(range(n+1), m)."""
        by_sample = np.ascontiguousarray(np.moveaxis(matrix, 0, -1))  # (n+1, m, T): samples innermost
        level = by_sample[:, 0, :]
        for k, (rows, sub, sign) in enumerate(self.levels, start=2):
            # det(R) = sum_j sign_j M[R_j, k-1] det(R without R_j, columns 0..k-2)
            column = by_sample[:, k - 1, :]
            expanded = np.zeros((len(rows), by_sample.shape[2]))
            for j in range(k):
                expanded += sign[j] * column[rows[:, j]] * level[sub[:, j]]
            level = expanded
        return level

    def scheme_indices(self, schemes: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """For schemes (S, m) of sorted joints: the column of det N_A, the columns of each
        numerator's minor (S, m) and Cramer's signs (m,)."""
        g_row = self.n
        det = np.array([self.index[tuple(s)] for s in schemes])
        numerators = np.array([[self.index[tuple(sorted(set(s) - {a})) + (g_row,)] for a in s] for s in schemes])
        # g sits last in the sorted numerator rows; row i of N_A is replaced: m-1-i swaps move it
        signs = np.array([(-1.0) ** (self.m - 1 - i) for i in range(self.m)])
        return det, numerators, signs


class EverySchemeTorques:
    """The torques of given schemes on every sample of one motion (module docstring).

    Args:
        n, m: the joints and the mobility.
        schemes: (S, m) actuated joints, each row sorted.
        chunk: samples computed at a time: 25 keeps a level of 3003 minors in the cache.
    """

    def __init__(self, n: int, m: int, schemes: np.ndarray, chunk: int = 25, numpy: bool = False):
        self.table = MinorTable(n, m)
        self.schemes = np.asarray(schemes)
        self.det_index, self.numerators, self.signs = self.table.scheme_indices(self.schemes)
        self.chunk = chunk
        self.numpy = numpy
        # the compiled expansion's tables: the same levels, flattened row by row
        self.native_tables = (
            [rows.ravel().tolist() for rows, _, _ in self.table.levels],
            [sub.ravel().tolist() for _, sub, _ in self.table.levels],
            [sign.tolist() for _, _, sign in self.table.levels],
            self.det_index.tolist(),
            self.numerators.ravel().tolist(),
            self.signs.tolist(),
        )

    def __call__(self, basis: np.ndarray, g: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Every scheme's torques.

        Args:
            basis: N at each sample, (T, n, m), orthonormal columns.
            g: N^T Gamma at each sample, (T, m).

        Returns:
            tau (S, m, T): each scheme's torques, in the order of its joints, samples innermost
            (inf or NaN where det N_A = 0); det (S, T): det N_A, whose absolute value bounds
            sigma_min(N_A) from below.
        """
        if not self.numpy:
            import nao_coop_native

            return nao_coop_native.scheme_torques(np.asarray(basis, float), np.asarray(g, float), *self.native_tables)
        samples, count = basis.shape[0], len(self.schemes)
        tau, det = np.empty((count, self.table.m, samples)), np.empty((count, samples))
        for start in range(0, samples, self.chunk):
            stop = min(start + self.chunk, samples)
            minors = self.table.minors(np.concatenate([basis[start:stop], g[start:stop, None, :]], axis=1))
            det[:, start:stop] = minors[self.det_index]
            with np.errstate(divide="ignore", invalid="ignore"):
                tau[:, :, start:stop] = minors[self.numerators] * self.signs[:, None] / det[:, None, start:stop]
        return tau, det
