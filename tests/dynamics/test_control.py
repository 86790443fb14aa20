"""The controller's law and its reference (control.py)."""

from __future__ import annotations

import numpy as np


def test_reference_sample_exact_on_the_grid_interpolated_between():

    from nao_coop_dynamics.control.control import reference_sample

    times = [0.0, 0.01, 0.02]
    samples = [tuple(np.full(10, v) * s for s in (1.0, 2.0, 3.0)) for v in (0.0, 1.0, 2.0)]
    assert reference_sample(times, samples, 0.01, 0.006) is samples[1]  # lock-step: the sample itself
    between = reference_sample(times, samples, 0.0125, 0.006)
    assert np.allclose(between[0], 1.25) and np.allclose(between[2], 3.75)  # a real-time phase
    assert np.allclose(reference_sample(times, samples, 0.025, 0.006)[0], 2.0)  # past the last, within tolerance
    assert reference_sample(times, samples, 0.03, 0.006) is None  # the stream stopped
    assert reference_sample(times, samples, -0.001, 0.006) is None


def test_stacked_samples_give_the_same_reference_to_the_last_bit():
    """The controller keeps each sample as one (3, 10) array: the same numbers as the
    interpolation of three arrays, each on its own."""
    from hypothesis import given, settings
    from hypothesis import strategies as st

    from nao_coop_dynamics.control.control import reference_sample

    values = st.lists(st.floats(-10, 10), min_size=30, max_size=30)

    @settings(max_examples=200, deadline=None)
    @given(a=values, b=values, t=st.floats(0.0, 0.016))
    def check(a, b, t):
        times = [0.0, 0.01]
        stacked = [np.reshape(v, (3, 10)) for v in (a, b)]
        got = reference_sample(times, stacked, t, 0.006)
        if t > 0.01 + 0.006:
            assert got is None
            return
        if t >= 0.01 - 1e-9:
            expected = stacked[1]
        elif t <= 1e-9:
            expected = stacked[0]
        else:
            w = t / 0.01
            expected = [(1.0 - w) * x + w * y for x, y in zip(stacked[0], stacked[1])]  # row by row
        for row_got, row_expected in zip(got, expected):
            np.testing.assert_array_equal(row_got, row_expected)

    check()
