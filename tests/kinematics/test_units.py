"""Unit conversion of config values (units.py): round trips, dimensions, clear refusals."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.model.units import LENGTH_SCALE, UnitError, factor_to_si, from_si, known_units, to_si

values = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False)


@given(value=values, unit=st.sampled_from(known_units()))
def test_to_si_and_back_is_the_identity(value, unit):
    assert from_si(to_si(value, unit), unit) == pytest.approx(value, rel=1e-12, abs=1e-12)


@pytest.mark.parametrize(
    "value, unit, dimension, si",
    [
        (1500.0, "mm", "length", 1.5),
        (250.0, "g", "mass", 0.25),
        (180.0, "deg", "angle", math.pi),
        (60.0, "rpm", "angular_speed", 2.0 * math.pi),
        (2.0, "mNm", "torque", 2e-3),
        (1.0, "g mm^2", "inertia", 1e-9),
        (1.0, "g mm", "first_moment", 1e-6),
    ],
)
def test_known_factors(value, unit, dimension, si):
    assert to_si(value, unit, dimension) == pytest.approx(si, rel=1e-15)


def test_si_units_have_factor_one():
    for unit in ("m", "kg", "rad", "s", "rad/s", "Nm", "kg m^2", "kg m", "N m s/rad"):
        assert factor_to_si(unit) == 1.0


def test_an_unknown_unit_is_refused_naming_the_known_ones():
    with pytest.raises(UnitError, match=r"unknown unit 'inch' \(known: .*mm"):
        factor_to_si("inch")


def test_a_unit_of_the_wrong_dimension_is_refused():
    with pytest.raises(UnitError, match="'kg' measures mass, not length"):
        to_si(1.0, "kg", "length")
    assert isinstance(UnitError("x"), ValueError)  # callers catch ValueError for a clear line


def test_the_length_scale_is_a_forearm():
    assert 0.01 < LENGTH_SCALE < 1.0  # of the order of NAO's links: rows of moments and forces weigh alike
