"""analysis/pair_mirror.py: two equal arms facing each other are each other's image by a rotation,
NAO's URDF by a reflection with NAO's own sign convention; a found image holds at any other
configuration; the census gives a scheme and its image the same verdict; arms whose masses
differ are not images."""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.analysis import pair_mirror as pm
from nao_coop_kinematics.analysis.pair_census import pair_census

from .robots import SHIPPED, pair


@functools.cache
def mirror(name: str):
    return pm.pair_mirror(pair(name))


SYMMETRIC = [name for name in SHIPPED if mirror(name) is not None]


def test_equal_copies_are_images_by_a_rotation_and_nao_by_its_own_reflection():
    for name in ("so101_pair", "ur5_pair"):  # one URDF used twice, the second base turned
        m = mirror(name)
        assert m is not None and np.linalg.det(m.transform[:3, :3]) == pytest.approx(1.0)
        assert (m.signs == 1).all()
    nao = mirror("nao_t14_urdf")
    assert nao is not None and np.linalg.det(nao.transform[:3, :3]) == pytest.approx(-1.0)
    # the sagittal plane: y -> -y; the pitch turns the same way on both sides, the rest opposite
    np.testing.assert_allclose(nao.transform[:3, :3], np.diag([1.0, -1.0, 1.0]), atol=1e-9)
    np.testing.assert_array_equal(nao.signs, [1, -1, -1, -1, -1])


@pytest.mark.parametrize("name", SYMMETRIC)
@settings(max_examples=10, deadline=None)
@given(data=st.data())
def test_an_image_holds_at_any_configuration(name, data):
    p, m = pair(name), mirror(name)
    n1 = p.n_first
    q1 = np.array([data.draw(st.floats(lo, hi)) for lo, hi in zip(p.lower[:n1], p.upper[:n1])])
    model = p.bare
    (a, axes_a), (b, axes_b) = pm._points(p, model, model.createData(), np.concatenate([q1, m.signs * q1]))
    rotation, shift = m.transform[:3, :3], m.transform[:3, 3]
    np.testing.assert_allclose(a @ rotation.T + shift, b, atol=1e-7)
    np.testing.assert_allclose(np.abs(np.sum((axes_a @ rotation.T) * axes_b, axis=1)), 1.0, atol=1e-9)


@pytest.mark.parametrize("name", SYMMETRIC)
def test_the_census_gives_a_scheme_and_its_image_the_same_verdict(name):
    p, m = pair(name), mirror(name)
    verdicts = {tuple(v.actuated): v.admissible for v in pair_census(p).verdicts}
    assert all(verdicts[m.scheme(s)] == admissible for s, admissible in verdicts.items())
    assert all(m.scheme(m.scheme(s)) == s for s in verdicts)  # an involution


def test_arms_whose_masses_differ_are_not_images():
    p = pair("so101_pair")
    bare = pin.Model(p.bare)
    joint = bare.getJointId(p.joint_names[-1])
    inertia = bare.inertias[joint]
    bare.inertias[joint] = pin.Inertia(inertia.mass * 1.01, inertia.lever, inertia.inertia)
    assert pm.pair_mirror(dataclasses.replace(p, bare=bare)) is None


def test_another_pairing_of_the_joints_would_break_the_census_symmetry():
    """NAO's URDF, 64 inadmissible schemes that are not their own image: pairing joint k with the
    other arm's joint n1 - 1 - k instead moves verdicts (the check above can fail)."""
    p = pair("nao_t14_urdf")
    n1 = p.n_first
    verdicts = {tuple(v.actuated): v.admissible for v in pair_census(p).verdicts}

    def other(j: int) -> int:
        return 2 * n1 - 1 - j if j < n1 else n1 - 1 - (j - n1)

    moved = [s for s, a in verdicts.items() if verdicts[tuple(sorted(other(j) for j in s))] != a]
    assert moved
