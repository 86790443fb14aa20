"""The controller's edge reports (controller_edges.py).

:data:`CASES` is the table, as data: events ``("stale",)`` (the watchdog found the input
stale), ``("fresh",)`` (a cycle ran on fresh input) and ``("cycle", singular, saturated)``; for
each event the reports (their log kinds) it makes.
"""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.runtime.controller_edges import ControllerEdges, Report

CASES = [
    ("a regular cycle reports nothing", [("cycle", False, False)], [[]]),
    ("stale input: one report, not one per watch", [("stale",), ("stale",)], [["stale_input"], []]),
    (
        "fresh input after stale: recovered, once",
        [("stale",), ("fresh",), ("fresh",)],
        [["stale_input"], ["recovered"], []],
    ),
    ("fresh input that was never stale reports nothing", [("fresh",)], [[]]),
    (
        "a singular pose: at its onset and at its clear",
        [("cycle", True, False), ("cycle", True, False), ("cycle", False, False)],
        [["singular"], [], ["singular_clear"]],
    ),
    (
        "a saturation: at its onset and at its clear",
        [("cycle", False, True), ("cycle", False, True), ("cycle", False, False)],
        [["saturation"], [], ["saturation_clear"]],
    ),
    (
        "both at once: the singular pose first",
        [("cycle", True, True), ("cycle", False, False)],
        [["singular", "saturation"], ["singular_clear", "saturation_clear"]],
    ),
    (
        "the input and the pose are apart",
        [("cycle", True, False), ("stale",), ("fresh",), ("cycle", True, False)],
        [["singular"], ["stale_input"], ["recovered"], []],
    ),
]


def play(edges: ControllerEdges, event: tuple) -> list[str]:
    if event[0] == "cycle":
        return list(edges.cycle(event[1], event[2]))
    report = edges.input(stale=event[0] == "stale")
    return [] if report is None else [report]


@pytest.mark.parametrize("name, events, outcomes", CASES, ids=[case[0] for case in CASES])
def test_the_table(name, events, outcomes):
    edges = ControllerEdges()
    assert [play(edges, event) for event in events] == outcomes


def test_onsets_are_warnings_and_clears_are_not():
    assert {r for r in Report if r.warning} == {"stale_input", "singular", "saturation"}


@given(st.lists(st.tuples(st.booleans(), st.booleans()), max_size=50))
def test_quiet_exactly_when_neither_holds_and_reports_alternate(cycles):
    edges, singular_reports = ControllerEdges(), []
    for singular, saturated in cycles:
        reports = edges.cycle(singular, saturated)
        assert edges.quiet == (not singular and not saturated)
        singular_reports += [r for r in reports if r.startswith("singular")]
    assert all(a != b for a, b in zip(singular_reports, singular_reports[1:]))
