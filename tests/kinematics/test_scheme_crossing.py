"""The search for a scheme that can cross a goal (scheme_crossing.py)."""

from __future__ import annotations

import numpy as np

from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.planning.reference import PlanningError
from nao_coop_kinematics.planning.scheme_crossing import CrossingSearch, crossing_candidates
from nao_coop_kinematics.schemes import SchemeTable, all_schemes

TABLE = SchemeTable(load_table2())


def test_candidates_share_most_joints_first_and_use_only_given_joints():
    active = TABLE.parse("4")
    cooperative = [s for s in all_schemes() if s.cooperative]
    given = {0, 1, 2, 5, 7}
    candidates = crossing_candidates(cooperative, active, given)
    assert active not in candidates and all(set(s.actuated) <= given for s in candidates)
    shared = [len(set(s.actuated) & set(active.actuated)) for s in candidates]
    assert shared == sorted(shared, reverse=True) and shared[0] == 3


def test_the_search_skips_what_does_not_plan_and_stops_at_the_deadline():
    candidates = [TABLE.parse(n) for n in ("41", "40", "12")]
    search = CrossingSearch(candidates, np.zeros(10), 1.0, "singular", np.zeros(10), 0, deadline=10.0)

    def plan(scheme):
        if scheme == candidates[0]:
            raise PlanningError("no")
        return f"path of {scheme}"

    assert search.next_plan(plan, lambda: 0.0) == (candidates[1], f"path of {candidates[1]}")
    search.refuse(candidates[1], "torques")
    assert search.next_plan(plan, lambda: 10.4) == (candidates[2], f"path of {candidates[2]}")  # +0.5 s a refusal
    assert search.next_plan(plan, lambda: 0.0) is None
    assert "switches refused" in search.failure() and "torques" in search.failure()
    late = CrossingSearch(candidates, np.zeros(10), 1.0, "x", np.zeros(10), 0, deadline=0.0)
    assert late.next_plan(plan, lambda: 1.0) is None
