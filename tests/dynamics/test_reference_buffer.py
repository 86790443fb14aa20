"""The controller's reference buffer (reference_buffer.py).

:data:`CASES` is the table, as data: events ``("add", t)`` (a sample for time t, its value t
in every entry, so that an interpolated reference tells where it lies), ``("at", t)`` (the
reference for time t: its value, or None) and ``("clear",)``; after each event the times kept.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.runtime.reference_buffer import ReferenceBuffer

TOLERANCE = 0.006

CASES = [
    ("samples are kept in order", [("add", 1.0), ("add", 1.01)], [None, None], [[1.0], [1.0, 1.01]]),
    ("a sample's own time gives the sample", [("add", 1.0), ("at", 1.0)], [None, 1.0], [[1.0], [1.0]]),
    (
        "between two samples, linearly; what is before the one at or before t is dropped",
        [("add", 1.0), ("add", 1.01), ("add", 1.02), ("at", 1.015)],
        [None, None, None, 1.015],
        [[1.0], [1.0, 1.01], [1.0, 1.01, 1.02], [1.01, 1.02]],
    ),
    (
        "past the last sample by at most the tolerance, the last sample",
        [("add", 1.0), ("at", 1.005)],
        [None, 1.0],
        [[1.0], [1.0]],
    ),
    ("past it by more, none (the stream stopped)", [("add", 1.0), ("at", 1.01)], [None, None], [[1.0], [1.0]]),
    ("before the first sample, none", [("add", 1.0), ("at", 0.9)], [None, None], [[1.0], [1.0]]),
    (
        "a re-planned sample replaces everything from its time on",
        [("add", 1.0), ("add", 1.01), ("add", 1.02), ("add", 1.01)],
        [None, None, None, None],
        [[1.0], [1.0, 1.01], [1.0, 1.01, 1.02], [1.0, 1.01]],
    ),
    (
        "one between kept samples cuts from there",
        [("add", 1.0), ("add", 1.02), ("add", 1.01)],
        [None, None, None],
        [[1.0], [1.0, 1.02], [1.0, 1.01]],
    ),
    ("clear drops everything", [("add", 1.0), ("clear",), ("at", 1.0)], [None, None, None], [[1.0], [], []]),
]


def play(buffer: ReferenceBuffer, event: tuple):
    if event[0] == "add":
        buffer.add(event[1], np.full((3, 10), event[1]))
        return None
    if event[0] == "clear":
        buffer.clear()
        return None
    reference = buffer.at(event[1], TOLERANCE)
    return None if reference is None else float(np.asarray(reference)[0, 0])


@pytest.mark.parametrize("name, events, outcomes, kept", CASES, ids=[case[0] for case in CASES])
def test_the_table(name, events, outcomes, kept):
    buffer, got, times = ReferenceBuffer(), [], []
    for event in events:
        got.append(play(buffer, event))
        times.append(list(buffer.times))
    assert got == pytest.approx(outcomes) if any(o is not None for o in outcomes) else got == outcomes
    assert times == kept and len(buffer.samples) == len(buffer.times)


@given(st.lists(st.tuples(st.booleans(), st.floats(0.0, 2.0)), max_size=40))
def test_the_times_stay_increasing_and_a_lookup_is_within_the_samples(events):
    buffer = ReferenceBuffer()
    for add, t in events:
        if add:
            buffer.add(t, np.full((3, 10), t))
        else:
            reference = buffer.at(t, TOLERANCE)
            if reference is not None:
                value = float(np.asarray(reference)[0, 0])
                assert buffer.times[0] - 1e-12 <= value <= buffer.times[-1] + 1e-12
        assert all(a < b for a, b in zip(buffer.times, buffer.times[1:]))
        assert len(buffer.samples) == len(buffer.times)
