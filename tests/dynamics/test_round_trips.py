"""The driver's round trips (round_trips.py): a ring of the last few, their percentiles."""

from __future__ import annotations

import numpy as np

from nao_coop_dynamics.runtime.round_trips import RoundTrips


def test_nothing_recorded_no_summary():
    assert RoundTrips(4).summary() is None


def test_the_summary_is_over_the_last_size_round_trips():
    trips = RoundTrips(4)
    for seconds in (1.0, 0.001, 0.002, 0.003, 0.004):  # the first pushed out of the ring
        trips.record(seconds)
    p50, p99 = np.percentile([0.001, 0.002, 0.003, 0.004], [50, 99]) * 1e3
    assert trips.count == 5
    assert trips.summary() == f"p50 {p50:.3f} ms p99 {p99:.3f} ms (last 4 commands)"
