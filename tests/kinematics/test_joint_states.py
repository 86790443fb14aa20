"""order_by_name: a message in the known order (the fast path) and the same message in any
other order give the same values; a non-finite value is refused either way."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.runtime.joint_states import JointStateError, order_by_name

KNOWN = [f"J{i}" for i in range(10)]
floats = st.floats(-10.0, 10.0, allow_nan=False)


@given(values=st.lists(floats, min_size=10, max_size=10), order=st.permutations(range(10)))
def test_the_known_order_and_any_other_order_give_the_same_values(values, order):
    in_order = order_by_name(KNOWN, values, KNOWN, "position")
    shuffled = order_by_name([KNOWN[i] for i in order], [values[i] for i in order], KNOWN, "position")
    np.testing.assert_array_equal(in_order, np.array(values))
    np.testing.assert_array_equal(shuffled, in_order)


@given(values=st.lists(floats, min_size=10, max_size=10), bad=st.integers(0, 9), shuffle=st.booleans())
def test_a_value_that_is_not_finite_is_refused_in_either_path(values, bad, shuffle):
    values[bad] = float("nan")
    names = list(reversed(KNOWN)) if shuffle else KNOWN
    with pytest.raises(JointStateError) as error:
        order_by_name(names, list(reversed(values)) if shuffle else values, KNOWN, "position")
    assert error.value.kind == "not_finite" and KNOWN[bad] in str(error.value)
