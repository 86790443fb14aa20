"""Small dense linear algebra on the hot paths, straight to LAPACK.

``numpy.linalg.solve`` and ``svd`` spend most of their time, on 6x6 matrices, in Python
checks and error-state handling (5 and 7 us against 1.2 and 3.9 us here): the closure and
the CLIDM call them millions of times in the study.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import lapack


def solve(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """x with matrix @ x = rhs (LU with partial pivoting); LinAlgError if singular."""
    _, _, x, info = lapack.dgesv(matrix, rhs)
    if info > 0:
        raise np.linalg.LinAlgError("singular matrix")
    if info < 0:
        raise ValueError(f"dgesv: argument {-info} is invalid")
    return x


def singular_values(matrix: np.ndarray) -> np.ndarray:
    """Singular values, largest first."""
    _, sigma, _, info = lapack.dgesdd(matrix, compute_uv=0)
    if info != 0:
        raise np.linalg.LinAlgError(f"dgesdd did not converge (info {info})")
    return sigma
