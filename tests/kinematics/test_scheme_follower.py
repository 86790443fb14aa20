"""The scheme a node works under (scheme_follower.py)."""

from __future__ import annotations

import pytest

from nao_coop_kinematics.actuation import ActuatedSet
from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.runtime.scheme_follower import SchemeFollower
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
