"""The real-time judge (ros/real_time.py): a miss with the loop on time fails, a miss the run
explains is reported (a tracking bound or any other miss), a late step is seen."""

from __future__ import annotations

import pytest

from .real_time import RealTimeShortfall, assert_kept, assert_tracked, late_steps, overload_lines, summary_shortfalls


def test_a_miss_with_the_loop_on_time_fails():
    with pytest.raises(AssertionError, match="with the loop on time"):
        assert_tracked(6e-3, 5e-3, [])


def test_a_miss_the_run_explains_is_reported_not_failed():
    with pytest.warns(RealTimeShortfall, match="12.0 mrad >= 5.0 mrad: not judged"):
        assert_tracked(12e-3, 5e-3, ["a step 40 ms after the one before (period 10 ms)"])


def test_tracking_within_the_bound_passes_whatever_the_machine_did():
    assert_tracked(1e-3, 5e-3, ["3 cycles on a stale input"])


def test_any_other_miss_is_judged_the_same_way():
    assert_kept(True, "the live switch refused", [])
    with pytest.raises(AssertionError, match="the live switch refused with the loop on time"):
        assert_kept(False, "the live switch refused", [])
    with pytest.warns(RealTimeShortfall, match="the live switch refused: not judged.*1 signs, the first: 4 stale"):
        assert_kept(False, "the live switch refused", ["4 stale cycles"])


def test_late_steps_are_the_gaps_over_two_periods():
    assert late_steps([0.0, 0.01, 0.02, 0.05, 0.06], 0.01) == ["a step 30 ms after the one before (period 10 ms)"]
    assert late_steps([0.0, 0.01, 0.025], 0.01) == []


def test_overload_lines_and_summary_shortfalls_name_what_fell_behind():
    logs = ["[INFO] fine", "[WARN] [kinematics]: [joint_states/stale] joint_states dropped: 0.3 s old"]
    assert overload_lines(logs) == [logs[1]]
    logged = ["[WARN] [100.500000000] [sim_driver]: [stale_input] no command", "[WARN] [102.0] [x]: [stale_input] a"]
    assert overload_lines(logged, since=101.0) == [logged[1]] and overload_lines(logged) == logged
    assert overload_lines(logs, since=0.0) == []  # a line without its time is not counted after one
    run = {"stale_cycles": 0, "on_time_share": 1.0, "loop_rate_hz": 99.5}
    assert summary_shortfalls(run, 100.0) == []
    run = {"stale_cycles": 4, "on_time_share": 0.9, "loop_rate_hz": 80.0}
    assert len(summary_shortfalls(run, 100.0)) == 3
