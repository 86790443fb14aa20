"""viz/pair_scene.py: a described pair's scene. Its links lie where Pinocchio's own geometry
model puts the URDF's visuals, at any configuration; each link and joint takes the colour of its
joint's role under any scheme; the object spans the first tip and the grasp frame; the texts
name the robot's joints."""

from __future__ import annotations

import functools
import os

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.closure.pair_closure import closed_initial
from nao_coop_kinematics.model.pair_urdf import pair_urdf
from nao_coop_kinematics.runtime.suite_robot import DescribedJointSet
from nao_coop_kinematics.viz.pair_scene import PairScene
from nao_coop_kinematics.viz.scene import ACTUATED, JOINTS, LINKS, OBJECT_NS, PASSIVE, SATURATED, TORSO, SceneInputs

from .robots import SHIPPED, pair

ROBOTS = ["so101_pair", "baxter"]  # meshes alone; meshes, boxes and cylinders


@functools.cache
def scene(name: str) -> PairScene:
    return PairScene(closed_initial(pair(name)))


@functools.cache
def pinocchio_visuals(name: str):
    """Pinocchio's visual geometry of the same URDF (it loads every mesh: a few seconds)."""
    p = scene(name).pair
    dirs = [os.path.join(prefix, "share") for prefix in os.environ["AMENT_PREFIX_PATH"].split(os.pathsep) if prefix]
    return pin.buildGeomFromUrdfString(p.model, pair_urdf(p), pin.GeometryType.VISUAL, package_dirs=dirs)


def _pose(marker) -> np.ndarray:
    x, y, z, w = marker.orientation
    return pin.SE3(pin.Quaternion(w, x, y, z).matrix(), marker.position).homogeneous


@pytest.mark.parametrize("name", ROBOTS)
@settings(max_examples=5, deadline=None)
@given(data=st.data())
def test_the_links_lie_where_pinocchio_puts_the_urdf_s_visuals(name, data):
    s = scene(name)
    p = s.pair
    q = np.array([data.draw(st.floats(lo, hi)) for lo, hi in zip(p.lower, p.upper)])
    geometry = pinocchio_visuals(name)
    model_data, geometry_data = p.model.createData(), geometry.createData()
    pin.updateGeometryPlacements(p.model, model_data, geometry, geometry_data, p.to_pinocchio(q))
    # Pinocchio names a link's k-th visual LINK_k, in its own order
    expected = {g.name: geometry_data.oMg[k].homogeneous for k, g in enumerate(geometry.geometryObjects)}
    links = [m for m in s.markers(SceneInputs(q=q)) if m.namespace == LINKS]
    assert len(links) == len(expected) - sum(name.startswith("held_object") for name in expected)
    seen: dict[str, int] = {}
    for marker, (visual, _, _) in zip(links, s.visuals):
        k = seen[visual.link] = seen.get(visual.link, -1) + 1
        assert np.allclose(_pose(marker), expected[f"{visual.link}_{k}"], atol=1e-9)


@pytest.mark.parametrize("name", SHIPPED)
def test_every_shipped_robot_has_a_scene_with_its_joints_and_its_object(name):
    s = scene(name)
    p = s.pair
    markers = s.markers(SceneInputs(q=p.q_initial))
    joints = [m for m in markers if m.namespace == JOINTS]
    assert [m.id for m in joints] == list(range(p.n))
    (box,) = [m for m in markers if m.namespace == OBJECT_NS]
    data = p.model.createData()
    pin.framesForwardKinematics(p.model, data, p.to_pinocchio(p.q_initial))
    tip, grasp = data.oMf[p.tip_frames[0]].translation, data.oMf[p.grasp_frame].translation
    # the box's end faces on the first tip and the grasp: both hands hold it
    x, y, z, w = box.orientation
    axis = pin.Quaternion(w, x, y, z).matrix()[:, 0]
    ends = (box.position - 0.5 * box.scale[0] * axis, box.position + 0.5 * box.scale[0] * axis)
    assert np.allclose(ends[0], tip, atol=1e-9) and np.allclose(ends[1], grasp, atol=1e-9)
    assert [m.text for m in markers if m.text.startswith("scheme")] == ["scheme: none received yet"]


@pytest.mark.parametrize("name", ROBOTS)
@given(data=st.data())
def test_each_joint_and_link_takes_its_role_s_colour(name, data):
    s = scene(name)
    p = s.pair
    chosen = data.draw(st.sets(st.integers(0, p.n - 1), min_size=1))
    saturated = data.draw(st.sets(st.sampled_from(sorted(chosen))))
    scheme = DescribedJointSet(tuple(sorted(chosen)), p.n, p.n_first)
    inputs = SceneInputs(
        q=p.q_initial, scheme=scheme, saturated_joints=tuple(p.joint_names[j] for j in saturated), tracking_error=0.1
    )
    markers = s.markers(inputs)

    def role(j):
        if j is None:
            return TORSO
        return SATURATED if j in saturated else ACTUATED if j in chosen else PASSIVE

    for m in (m for m in markers if m.namespace == JOINTS):
        assert m.colour == role(m.id)
    for m, (_, _, joint) in zip((m for m in markers if m.namespace == LINKS), s.visuals):
        assert np.allclose(m.colour[:3], role(joint)[:3])
    text = next(m.text for m in markers if m.text.startswith("scheme "))
    assert scheme.mask in text and "Table 2" not in text
    assert all(p.joint_names[j] in text for j in chosen)
    if saturated:
        assert any("SATURATED" in m.text for m in markers)


def test_every_link_that_moves_belongs_to_a_chain_joint():
    """Baxter's head and torso ride on the base; its arms' links on their joints."""
    s = scene("baxter")
    moving = {joint for _, _, joint in s.visuals if joint is not None}
    assert moving and moving <= set(range(s.pair.n))
    assert any(joint is None for _, _, joint in s.visuals)
