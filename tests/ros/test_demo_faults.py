"""``nao-coop demo --motor-fault``: a motor cut mid-demo in lock-step (both engines, and just after
a scheduled switch) is detected, switched around within 3 cycles of its detection, and tracking
recovers within 0.5 s; a loss no admissible scheme survives is reported fatal. Read from the
summary JSON (bags/faults.py)."""

from __future__ import annotations

import json

import pytest

from ros.demo_runner import demo

CYCLE = 0.01  # config/suite.yaml's 100 Hz


def passive_in(mask: str, joint: int) -> bool:
    """Joint ``joint`` (1-based) is passive in ``mask`` ("10100-10001")."""
    return mask.replace("-", "")[joint - 1] == "0"


def assert_switched_around(result, tmp_path, joint: str, number: int, t: float) -> dict:
    """The run's one fault: detected, switched within 3 cycles to a scheme leaving it passive,
    tracking back within 0.5 s; the fault's summary object."""
    assert result.returncode == 0, result.stdout + result.stderr
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert all(code == 0 for code in summary["exit_codes"].values()), summary["exit_codes"]
    assert summary["recorded"].get("/motor_health", 0) >= 1  # the detector's report, in the bag
    (fault,) = summary["faults"]
    shown = json.dumps(fault)
    assert fault["joint"] == joint and fault["t"] == t and fault["actuated"] and not fault["fatal"], shown
    assert fault["detected_after_s"] is not None and fault["detected_after_s"] < 0.2, shown
    assert fault["switched_to"] is not None and passive_in(fault["switched_to"], number), shown
    assert fault["switched_after_s"] - fault["detected_after_s"] <= 3 * CYCLE + 1e-9, shown
    assert fault["recovered_after_s"] is not None and fault["recovered_after_s"] <= 0.5, shown
    assert f"motor fault: {joint} cut at {t:.2f} s: detected after" in result.stdout
    return fault


# both engines: on MuJoCo the cut reads as 75-84 % of the torque missing (the joint's friction
# stands in for part of the motor), which is FAILED all the same (fault_response.FAILED_FRACTION);
# its recovery threshold is the run's own (twice its rms before the fault: MuJoCo's friction)
@pytest.mark.parametrize("engine", ["exact", "mujoco"])
def test_a_motor_cut_mid_demo_is_switched_around_and_tracking_recovers(tmp_path, engine):
    # RShoulderRoll (joint 2) carries a motor under no. 4 (11100-00100, the scheme at start), cut
    # while the second move runs, before the scheduled switch to no. 41 (which leaves it passive)
    result = demo(tmp_path, "--lockstep", "--engine", engine, "--no-scene", "--motor-fault", "2:2.0")
    fault = assert_switched_around(result, tmp_path, "RShoulderRoll", 2, 2.0)
    assert fault["switched_to"] != "10100-10001", json.dumps(fault)  # a fault switch, not the scheduled one


def test_a_cut_just_after_a_scheduled_switch_is_switched_around_at_once(tmp_path):
    # LWristYaw (joint 10) carries a motor under no. 41 (10100-10001), switched to at 2.5 s; in
    # lock-step the run outpaces the fallback worker, so at 4.0 s no table for no. 41 may be there
    # yet: the controller computes it at once (the plant waits) rather than switching seconds later
    result = demo(tmp_path, "--lockstep", "--engine", "exact", "--no-scene", "--motor-fault", "LWristYaw:4.0")
    assert_switched_around(result, tmp_path, "LWristYaw", 10, 4.0)


def test_losing_both_shoulder_pitches_is_reported_fatal(tmp_path):
    # every admissible scheme actuates a shoulder pitch (nao-coop schemes --faults): once the right
    # one is lost (under no. 4, 11100-00100), whatever the suite switched to actuates the left one,
    # and losing it too is fatal
    result = demo(
        tmp_path, "--lockstep", "--engine", "exact", "--no-scene",
        "--motor-fault", "RShoulderPitch:2.0", "--motor-fault", "LShoulderPitch:3.0",
    )  # fmt: skip
    assert result.returncode == 0, result.stdout + result.stderr
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert all(code == 0 for code in summary["exit_codes"].values()), summary["exit_codes"]
    first, second = summary["faults"]
    assert first["actuated"] and not first["fatal"], json.dumps(first)
    assert second["actuated"] and second["fatal"] and second["switched_to"] is None, json.dumps(second)
    assert "motor fault: LShoulderPitch cut at 3.00 s: FATAL" in result.stdout
