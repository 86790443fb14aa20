"""Onsets and clears of a condition (edges.py)."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.runtime.edges import Edge, EdgeDetector


@given(st.lists(st.booleans(), max_size=50))
def test_one_edge_per_change(values):
    detector, edges, previous = EdgeDetector(), [], False
    for value in values:
        edge = detector.update(value)
        assert (edge is not None) == (value != previous)
        if edge is not None:
            assert edge == (Edge.ONSET if value else Edge.CLEAR)
            edges.append(edge)
        previous = value
    assert all(a != b for a, b in zip(edges, edges[1:]))  # onsets and clears alternate
