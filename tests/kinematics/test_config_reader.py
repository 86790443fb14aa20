"""model/config_reader.py: numbers, multiples of pi and named values read; each wrong value one
ConfigError naming the file and the key."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.model.config_reader import ConfigError, ConfigReader, join_key

READER = ConfigReader("robot.yaml", {"half": 0.5})


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_a_number_reads_as_itself(value):
    assert READER.number(value, "k") == value


@pytest.mark.parametrize(
    "text, value",
    [("pi", math.pi), ("-pi/2", -math.pi / 2), ("2*pi", 2 * math.pi), ("0.5 pi / 4", 0.5 * math.pi / 4), ("half", 0.5)],
)
def test_multiples_of_pi_and_named_values(text, value):
    assert READER.number(text, "k") == pytest.approx(value, abs=0)


@pytest.mark.parametrize(
    "call, fragment",
    [
        (lambda: READER.number(True, "a.b"), "robot.yaml: a.b: expected a number, got True"),
        (lambda: READER.number("ten", "a"), "robot.yaml: a: expected a number, a multiple of pi"),
        (lambda: READER.number(float("inf"), "a"), "robot.yaml: a: not finite"),
        (lambda: READER.integer(1.5, "n"), "robot.yaml: n: expected an integer"),
        (lambda: READER.vector([1, 2], 3, "v"), "robot.yaml: v: expected a list of 3 numbers"),
        (lambda: READER.vector([1, "x", 3], 3, "v"), "robot.yaml: v[1]: expected a number"),
        (lambda: READER.get({}, "key", "block"), "robot.yaml: block.key: missing key"),
        (lambda: READER.get([], "key", "block"), "robot.yaml: block: expected a mapping, got list"),
        (lambda: READER.rows({}, 2, "rows"), "robot.yaml: rows: expected a list of 2 entries, got dict"),
    ],
)
def test_each_wrong_value_is_one_line_naming_the_key(call, fragment):
    with pytest.raises(ConfigError) as raised:
        call()
    assert str(raised.value).startswith(fragment) and "\n" not in str(raised.value)


def test_a_vector_and_a_key_path():
    np.testing.assert_array_equal(READER.vector([1, "pi", "half"], 3, "v"), [1.0, math.pi, 0.5])
    assert join_key("", "k") == "k" and join_key("a", "k") == "a.k"
