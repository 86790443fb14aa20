"""The scheme a node works under (scheme_follower.py)."""

from __future__ import annotations

import pytest

from nao_coop_kinematics.actuation import ActuatedSet
from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.runtime.log_line import Severity
from nao_coop_kinematics.runtime.scheme_follower import Offer, SchemeFollower, superseded_line
from nao_coop_kinematics.schemes import SchemeError, SchemeTable

TABLE = SchemeTable(load_table2())


def test_a_new_scheme_waits_for_the_next_cycle():
    follower = SchemeFollower(TABLE, TABLE.parse("4"))
    follower.offer("10100-10001", 1)
    assert follower.scheme == TABLE.parse("4") and follower.sequence == 0  # not yet
    assert follower.adopt() is True
    assert follower.scheme.mask == "10100-10001" and follower.sequence == 1
    assert follower.adopt() is False  # nothing pending


def test_the_same_sequence_again_is_no_change_and_a_bad_mask_raises():
    follower = SchemeFollower(TABLE, TABLE.parse("4"))
    follower.offer("10100-10001", 0)  # the sequence in force: ignored
    assert follower.pending is None
    with pytest.raises(SchemeError):
        follower.offer("1111", 3)
    assert follower.pending is None
    follower.offer(TABLE.parse("4").mask, 2)  # a new sequence, the same scheme: adopted, unchanged
    assert follower.adopt() is False and follower.sequence == 2


def test_a_redundant_set_is_followed_with_a_four_joint_stand_in():
    follower = SchemeFollower(TABLE, TABLE.parse("41"))
    assert not follower.redundant
    follower.offer("10110-10001", 1)  # 41 plus joint 4
    assert follower.adopt() is True and follower.redundant
    assert follower.joint_set == ActuatedSet((0, 2, 3, 5, 9)) and follower.sequence == 1
    assert follower.scheme == follower.joint_set.minimal_schemes()[0]  # the default stand-in
    follower.choose_with(lambda s: s.minimal_schemes()[-1])
    assert follower.scheme == ActuatedSet((0, 2, 3, 5, 9)).minimal_schemes()[-1]
    follower.offer("10100-10001", 2)  # back to 41: its own scheme
    assert follower.adopt() is True and not follower.redundant
    assert follower.scheme == follower.joint_set == TABLE.parse("41")


# the fault rule (scheme_sequences.py): events in order -> what each offer returns, and the
# follower after them (sequence in force, pending sequence, floor). 3000 is a fault switch's.
M4, M41, BAD = TABLE.parse("4").mask, TABLE.parse("41").mask, "1111"
FAULT_RULE = [
    # a manager's switch, then a fault switch above it: both taken in turn
    ([(M41, 1), ("adopt", 0), (M4, 3000)], [Offer.PENDING, True, Offer.PENDING], (1, 3000, 3000)),
    # the manager's revert below the fault switch, pending or in force: ignored
    ([(M4, 3000), (M41, 2)], [Offer.PENDING, Offer.SUPERSEDED], (0, 3000, 3000)),
    (
        [(M4, 3000), ("adopt", 0), (M41, 2), (M41, 2999)],
        [Offer.PENDING, False, Offer.SUPERSEDED, Offer.SUPERSEDED],
        (3000, None, 3000),
    ),
    # a bad mask below the floor is superseded (not parsed); above it, it raises and the floor stays
    ([(M4, 3000), (BAD, 5)], [Offer.PENDING, Offer.SUPERSEDED], (0, 3000, 3000)),
    ([(BAD, 4000)], [SchemeError], (0, None, 0)),
    # the fault switch again (its sequence in force) and one above it: current, then taken
    (
        [(M41, 3000), ("adopt", 0), (M41, 3000), (M4, 3001)],
        [Offer.PENDING, True, Offer.CURRENT, Offer.PENDING],
        (3000, 3001, 3000),
    ),
    # a second fault switch raises the floor: the first one's sequence is ignored after it
    ([(M41, 3000), (M4, 5000), (M41, 3000)], [Offer.PENDING, Offer.PENDING, Offer.SUPERSEDED], (0, 5000, 5000)),
    # without a fault switch, a lower sequence is taken as before (the manager's revert)
    ([(M41, 5), (M4, 4)], [Offer.PENDING, Offer.PENDING], (0, 4, 0)),
]


@pytest.mark.parametrize("events, outcomes, after", FAULT_RULE)
def test_below_a_fault_switch_nothing_is_taken(events, outcomes, after):
    follower = SchemeFollower(TABLE, TABLE.parse("4"))
    got = []
    for mask, sequence in events:
        if mask == "adopt":
            got.append(follower.adopt())
            continue
        try:
            got.append(follower.offer(mask, sequence))
        except SchemeError:
            got.append(SchemeError)
    pending = follower.pending[0] if follower.pending is not None else None
    assert got == outcomes and (follower.sequence, pending, follower.fault_floor) == after


def test_the_superseded_line_names_the_announcement_and_the_floor():
    line = superseded_line(M41, 2, 3000)
    assert line.kind == "actuation_scheme/superseded" and line.severity == Severity.WARN
    assert M41 in line.text and "sequence 2" in line.text and "3000" in line.text
