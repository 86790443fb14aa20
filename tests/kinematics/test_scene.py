"""The scene's markers against the model: joint positions and axes, colours by scheme, the box."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.model.mdh import forward_kinematics
from nao_coop_kinematics.model.object_box import grasped_box
from nao_coop_kinematics.schemes import all_schemes
from nao_coop_kinematics.viz.scene import (
    ACTUATED,
    DANGER,
    GOOD,
    JOINTS,
    LINKS,
    OBJECT_NS,
    PASSIVE,
    SATURATED,
    STATUS,
    WARNING,
    WARNING_FACTOR,
    Scene,
    SceneInputs,
    margin_colour,
)

GRASP_NAO = np.array([0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0])
SCHEMES = all_schemes()


@pytest.fixture(scope="module")
def scene(config, model):
    box = grasped_box(model, config.from_nao(GRASP_NAO), [0.1, 0.05, 0.05], 0.2)
    return Scene(config, model, box)


def by_namespace(markers, namespace):
    return sorted((m for m in markers if m.namespace == namespace), key=lambda m: m.id)


def rotation_of(quaternion_xyzw):
    x, y, z, w = quaternion_xyzw
    return pin.Quaternion(w, x, y, z).toRotationMatrix()


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), scheme=st.sampled_from(SCHEMES))
def test_joints_sit_on_the_model_frames(config, scene, seed, scheme):
    """Each joint marker is at the MDH frame origin of eq. 1 (numpy product, independent of
    Pinocchio), its cylinder along the joint axis (the frame's z)."""
    q = np.random.default_rng(seed).uniform(config.lower_mdh, config.upper_mdh)
    joints = by_namespace(scene.markers(SceneInputs(q=q, scheme=scheme)), JOINTS)
    assert [m.id for m in joints] == list(range(10))
    for marker, frame in zip(joints, forward_kinematics(config.mdh, q)):
        assert np.allclose(marker.position, frame[:3, 3], atol=1e-12)
        assert np.allclose(rotation_of(marker.orientation)[:, 2], frame[:3, 2], atol=1e-12)


@pytest.mark.parametrize("scheme", SCHEMES[::7])
def test_colours_follow_the_scheme(config, scene, scheme):
    q = config.from_nao(GRASP_NAO)
    joints = by_namespace(scene.markers(SceneInputs(q=q, scheme=scheme)), JOINTS)
    actuated = [m.id for m in joints if m.colour == ACTUATED]
    assert actuated == list(scheme.actuated)
    assert all(m.colour == PASSIVE for m in joints if m.id not in scheme.actuated)
    # a saturated joint is flagged, whatever its role
    name = config.joint_names[scheme.actuated[0]]
    joints = by_namespace(
        scene.markers(SceneInputs(q=q, scheme=scheme, saturated_joints=(name,), tracking_error=0.1)), JOINTS
    )
    assert [m.id for m in joints if m.colour == SATURATED] == [scheme.actuated[0]]
    status = by_namespace(
        scene.markers(SceneInputs(q=q, scheme=scheme, saturated_joints=(name,), tracking_error=0.1)), STATUS
    )
    assert status[3].colour == DANGER and name in status[3].text


def test_links_and_object(config, model, scene):
    q_grasp = config.from_nao(GRASP_NAO)
    markers = scene.markers(SceneInputs(q=q_grasp))
    frames = forward_kinematics(config.mdh, q_grasp)
    strips = by_namespace(markers, LINKS)
    for arm, strip in enumerate(strips):
        # shoulder, elbow and wrist of the strip are MDH frames 1, 3 and 5 of that arm
        for point, j in zip(strip.points[1:4], (0, 2, 4)):
            assert np.allclose(point, frames[5 * arm + j][:3, 3], atol=1e-12)
    (box,) = by_namespace(markers, OBJECT_NS)
    # drawn from hand to hand: from the origin of frame 5 to that of frame 10
    right, left = frames[4][:3, 3], frames[9][:3, 3]
    assert np.allclose(box.position, 0.5 * (right + left), atol=1e-12)
    along = rotation_of(box.orientation)[:, 0]
    assert np.allclose(box.position - 0.5 * box.scale[0] * along, right, atol=1e-9)
    assert np.allclose(box.position + 0.5 * box.scale[0] * along, left, atol=1e-9)
    assert np.allclose(box.scale[1:], [0.05, 0.05])  # the two smaller sides of config/suite.yaml's box


def test_margin_turns_to_a_warning_near_a_singularity():
    margin = 0.01
    assert margin_colour(0.5 * margin, margin) == DANGER
    assert margin_colour(0.5 * (1 + WARNING_FACTOR) * margin, margin) == WARNING
    assert margin_colour(2 * WARNING_FACTOR * margin, margin) == GOOD


def test_texts_say_what_they_show(config, scene):
    scheme = SCHEMES[0]
    status = by_namespace(
        scene.markers(
            SceneInputs(
                q=config.from_nao(GRASP_NAO),
                scheme=scheme,
                paper_number=4,
                eta=1.25,
                sigma=0.02,
                margin=0.01,
                tracking_error=1e-3,
            )
        ),
        STATUS,
    )
    assert scheme.mask in status[0].text and "no. 4" in status[0].text
    assert config.joint_names[scheme.actuated[0]] in status[0].text
    assert "1.25" in status[1].text and status[2].colour == WARNING and status[3].colour == GOOD
    heights = [m.position[2] for m in status]
    assert heights == sorted(heights, reverse=True)  # one below the other
    empty = by_namespace(scene.markers(SceneInputs()), STATUS)
    assert all("yet" in m.text for m in empty)
    assert not by_namespace(scene.markers(SceneInputs()), JOINTS)


def test_ids_are_unique_per_namespace(config, scene):
    markers = scene.markers(SceneInputs(q=config.from_nao(GRASP_NAO), scheme=SCHEMES[3]))
    keys = [(m.namespace, m.id) for m in markers]
    assert len(keys) == len(set(keys))


def test_the_model_alone_gives_the_same_scene(config, model, scene):
    """Without the config (``nao-coop draw`` has only the chain), the torso, hands and names
    come from the model: the same markers."""
    if config.inertia_source != "nao_urdf":
        pytest.skip("the hands' length comes from NAO's wrist inertia")
    bare = Scene(None, model, scene.box)
    inputs = SceneInputs(q=config.from_nao(GRASP_NAO) + 0.1, scheme=SCHEMES[5], paper_number=5)
    for a, b in zip(scene.markers(inputs), bare.markers(inputs), strict=True):
        assert (a.namespace, a.id, a.kind, a.text, a.colour) == (b.namespace, b.id, b.kind, b.text, b.colour)
        for x, y in (
            (a.position, b.position),
            (a.orientation, b.orientation),
            (a.scale, b.scale),
            (a.points, b.points),
        ):
            assert np.allclose(x, y, atol=1e-12)
