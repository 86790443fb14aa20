"""model/urdf_visuals.py: a URDF's visuals as a viewer takes them, from every shipped robot's
URDF and from hand-written ones (defaults, every shape, bad numbers in one line)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.model.pair_urdf import pair_urdf
from nao_coop_kinematics.model.urdf_visuals import SHAPES, urdf_visuals

from .robots import SHIPPED, pair


def _urdf(visuals: str) -> str:
    return f'<robot name="r"><link name="a">{visuals}</link><link name="b"/></robot>'


@pytest.mark.parametrize("name", SHIPPED)
def test_every_shipped_robot_s_visuals_are_read(name):
    visuals = urdf_visuals(pair_urdf(pair(name)))
    assert visuals and all(v.kind in SHAPES for v in visuals)
    meshes = [v for v in visuals if v.kind == "mesh"]
    assert all(v.uri.startswith("package://") and len(v.size) == 3 for v in meshes)
    assert all(np.allclose(v.origin[3], [0, 0, 0, 1]) for v in visuals)


def test_the_shapes_and_their_defaults():
    text = _urdf(
        '<visual><geometry><mesh filename="package://p/m.stl"/></geometry></visual>'
        '<visual><origin xyz="1 2 3"/><geometry><box size="0.1 0.2 0.3"/></geometry></visual>'
        '<visual><geometry><cylinder radius="0.5" length="2"/></geometry></visual>'
        '<visual><geometry><sphere radius="0.25"/></geometry></visual>'
        '<visual><geometry><capsule radius="1" length="1"/></geometry></visual>'
    )
    mesh, box, cylinder, sphere = urdf_visuals(text)  # the capsule: no marker draws it
    assert (mesh.kind, mesh.size, mesh.uri) == ("mesh", (1.0, 1.0, 1.0), "package://p/m.stl")
    assert np.allclose(mesh.origin, np.eye(4))
    assert box.size == (0.1, 0.2, 0.3) and np.allclose(box.origin[:3, 3], [1, 2, 3])
    assert cylinder.size == (0.5, 2.0) and sphere.size == (0.25,)
    assert {v.link for v in (mesh, box, cylinder, sphere)} == {"a"}


@given(st.lists(st.floats(-np.pi, np.pi), min_size=3, max_size=3), st.lists(st.floats(-5, 5), min_size=3, max_size=3))
def test_the_origin_is_the_urdf_s_rpy_convention(rpy, xyz):
    """Pinocchio's own URDF parser places a fixed child link the same way."""
    text = (
        f'<robot name="r"><link name="a"><visual><origin xyz="{xyz[0]!r} {xyz[1]!r} {xyz[2]!r}" '
        f'rpy="{rpy[0]!r} {rpy[1]!r} {rpy[2]!r}"/><geometry><sphere radius="1"/></geometry></visual></link>'
        f'<link name="b"/><joint name="j" type="fixed"><parent link="a"/><child link="b"/>'
        f'<origin xyz="{xyz[0]!r} {xyz[1]!r} {xyz[2]!r}" rpy="{rpy[0]!r} {rpy[1]!r} {rpy[2]!r}"/></joint></robot>'
    )
    (visual,) = urdf_visuals(text)
    model = pin.buildModelFromXML(text)
    assert np.allclose(visual.origin, model.frames[model.getFrameId("b")].placement.homogeneous, atol=1e-12)


@pytest.mark.parametrize(
    "visual, fragment",
    [
        ('<visual><geometry><box size="1 2"/></geometry></visual>', "box size: '1 2' is not 3"),
        ('<visual><geometry><sphere radius="x"/></geometry></visual>', "sphere radius: 'x' is not 1 numbers"),
        ('<visual><origin xyz="0 0 nan"/><geometry><sphere radius="1"/></geometry></visual>', "origin xyz"),
        ("<visual><geometry><mesh/></geometry></visual>", "a mesh without a filename"),
    ],
)
def test_bad_numbers_are_one_line_naming_the_link(visual, fragment):
    with pytest.raises(ValueError, match="link 'a' visual 0") as error:
        urdf_visuals(_urdf(visual))
    assert fragment in str(error.value) and "\n" not in str(error.value)


def test_xml_that_does_not_parse():
    with pytest.raises(ValueError, match="the URDF does not parse"):
        urdf_visuals("<robot")
