"""Relative tolerances of the compiled kernels against their Python references (shared by
tests/kinematics/test_closure_kernel.py and tests/dynamics/test_kernel.py)."""

from __future__ import annotations

import numpy as np

RTOL = 1e-10


def close(a, b, rtol=RTOL, scale=None):
    """|a - b| <= rtol * (the size of b, or ``scale``), elementwise, NaN equal to NaN."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape
    same = (a == b) | (np.isnan(a) & np.isnan(b))
    finite = np.isfinite(b)
    size = np.abs(b[finite]).max(initial=0.0) if scale is None else scale
    ok = same | (finite & (np.abs(a - b) <= rtol * max(size, 1e-300)))
    assert ok.all(), f"kernel {a[~ok]} reference {b[~ok]}"


def close_sigma(a, b):
    """sigma to 1e-10 relative, and to 1e-11 absolute below 0.1.

    Near a singularity the solved q itself is only fixed to about eps / sigma (1.5e-12 at sigma
    7e-5, a case hypothesis found), and sigma moves with q at a rate of order one, so the two
    solvers' sigmas may differ by that much whatever their relative size; at an exact
    singularity both are rounding noise (~1e-16).
    """
    close(a, b, scale=max(abs(b), 0.1))
