"""Which joint_states a node uses (stamp_gate.py)."""

from __future__ import annotations


def test_stamp_gate_takes_recent_states_in_order():
    from nao_coop_kinematics.runtime.stamp_gate import StampGate

    gate = StampGate(max_age=0.25)
    assert gate.check(10.0, 10.0) == "ok"
    gate.accept(10.0)
    assert gate.check(10.0, 10.01) == "ok"  # the same state offered again
    assert gate.check(9.9, 10.01) == "out_of_order"
    assert gate.check(9.0, 10.0) == "stale" and gate.check(11.0, 10.0) == "from_the_future"
    assert gate.last == 10.0  # nothing refused moved it
    # simulated time starting again from 0 (a restarted lock-step driver): the clock went back too
    assert gate.check(0.0, 0.0) == "restart"


def test_admit_warns_and_drops_or_accepts():
    from nao_coop_kinematics.runtime.stamp_gate import StampGate, StampVerdict

    gate, warned = StampGate(max_age=0.25), []
    assert gate.admit(5.0, 5.0, lambda kind, message: warned.append(kind)) == StampVerdict.OK
    assert gate.admit(4.0, 5.1, lambda kind, message: warned.append(kind)) is None  # stale
    assert warned == ["joint_states/stale"] and gate.last == 5.0
