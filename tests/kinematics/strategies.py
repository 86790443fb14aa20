"""Hypothesis strategies shared by the kinematics tests."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

angles = st.floats(min_value=-np.pi, max_value=np.pi, allow_nan=False, allow_infinity=False)
configurations = st.lists(angles, min_size=10, max_size=10).map(np.array)
