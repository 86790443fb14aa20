"""``nao-coop demo --motor-fault``: a motor cut mid-demo in lock-step is detected, switched around
within 3 cycles of its detection, and tracking recovers within 0.5 s; a loss no admissible scheme
survives is reported fatal. Read from the summary JSON (bags/faults.py)."""

from __future__ import annotations

import json

import pytest

from .test_demo import demo

CYCLE = 0.01  # config/suite.yaml's 100 Hz


def passive_in(mask: str, joint: int) -> bool:
    """Joint ``joint`` (1-based) is passive in ``mask`` ("10100-10001")."""
    return mask.replace("-", "")[joint - 1] == "0"


# "mujoco" belongs here too (issue 27: both engines), once the detector reads MuJoCo's cut as one: today
# it reports it WEAK (75-84 % of the torque missing, the joints' friction standing in for the motor)
# and no fault switch follows
@pytest.mark.parametrize("engine", ["exact"])
def test_a_motor_cut_mid_demo_is_switched_around_and_tracking_recovers(tmp_path, engine):
    # RShoulderRoll (joint 2) carries a motor under no. 4 (11100-00100, the scheme at start), cut
    # while the second move runs, before the scheduled switch to no. 41 (which leaves it passive)
    result = demo(tmp_path, "--lockstep", "--engine", engine, "--no-scene", "--motor-fault", "2:2.0")
    assert result.returncode == 0, result.stdout + result.stderr
    summary = json.loads((tmp_path / "bag_summary.json").read_text())
    assert all(code == 0 for code in summary["exit_codes"].values()), summary["exit_codes"]
    assert summary["recorded"].get("/motor_health", 0) >= 1  # the detector's report, in the bag
    (fault,) = summary["faults"]
    shown = json.dumps(fault)
    assert fault["joint"] == "RShoulderRoll" and fault["t"] == 2.0 and fault["actuated"] and not fault["fatal"], shown
    assert fault["detected_after_s"] is not None and fault["detected_after_s"] < 0.2, shown
    assert fault["switched_to"] is not None and passive_in(fault["switched_to"], 2), shown
    assert fault["switched_after_s"] - fault["detected_after_s"] <= 3 * CYCLE + 1e-9, shown
    assert fault["recovered_after_s"] is not None and fault["recovered_after_s"] <= 0.5, shown
    assert "motor fault: RShoulderRoll cut at 2.00 s: detected after" in result.stdout


def test_losing_both_shoulder_pitches_is_reported_fatal(tmp_path):
    # every admissible scheme actuates a shoulder pitch (nao-coop schemes --faults): once the right
    # one is lost (under no. 4, 11100-00100), whatever the suite switched to actuates the left one,
    # and losing it too is fatal
    result = demo(
        tmp_path, "--lockstep", "--engine", "exact", "--no-scene",
        "--motor-fault", "RShoulderPitch:2.0", "--motor-fault", "LShoulderPitch:3.0",
    )  # fmt: skip
    assert result.returncode == 0, result.stdout + result.stderr
    summary = json.loads((tmp_path / "bag_summary.json").read_text())
    assert all(code == 0 for code in summary["exit_codes"].values()), summary["exit_codes"]
    first, second = summary["faults"]
    assert first["actuated"] and not first["fatal"], json.dumps(first)
    assert second["actuated"] and second["fatal"] and second["switched_to"] is None, json.dumps(second)
    assert "motor fault: LShoulderPitch cut at 3.00 s: FATAL" in result.stdout
