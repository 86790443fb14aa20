"""model/pair_urdf.py: the described pair's URDF with its object has the pair model's dynamics
(the same RNEA at random states, every shipped pair) and names the object link once."""

from __future__ import annotations

import os
import pathlib
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.model.pair_urdf import OBJECT_LINK, pair_urdf

from .robots import SHIPPED, pair

ROBOTS = [name for name in SHIPPED if name != "nao_t14"]


@settings(max_examples=20)
@given(st.sampled_from(ROBOTS), st.integers(0, 2**32 - 1))
def test_the_urdf_has_the_pair_models_dynamics(name, seed):
    p = pair(name)
    text = pair_urdf(p)
    model = pin.buildModelFromXML(text)
    model.gravity = p.model.gravity
    assert text.count(f'<link name="{OBJECT_LINK}"') == 1
    rng = np.random.default_rng(seed)
    q, qd, qdd = rng.uniform(p.lower, p.upper), rng.normal(size=p.n), rng.normal(size=p.n)
    ours = np.zeros(model.nq)
    v, a = np.zeros(model.nv), np.zeros(model.nv)
    for j, joint in enumerate(p.joint_names):
        index = model.joints[model.getJointId(joint)]
        ours[index.idx_q], v[index.idx_v], a[index.idx_v] = q[j], qd[j], qdd[j]
    tau = pin.rnea(model, model.createData(), ours, v, a)
    full_v, full_a = np.zeros(p.model.nv), np.zeros(p.model.nv)
    full_v[p.v_index], full_a[p.v_index] = qd, qdd
    expected = pin.rnea(p.model, p.model.createData(), p.to_pinocchio(q), full_v, full_a)[p.v_index]
    got = np.array([tau[model.joints[model.getJointId(joint)].idx_v] for joint in p.joint_names])
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-10 * max(1.0, np.abs(expected).max()))


def test_a_link_named_like_the_object_is_refused():
    import dataclasses

    p = pair("so101_pair")
    clashing = dataclasses.replace(p.reduced, urdf=p.reduced.urdf.replace("left_base_link", OBJECT_LINK))
    with pytest.raises(ValueError, match="already has a link 'held_object'"):
        pair_urdf(dataclasses.replace(p, reduced=clashing))


def resolve_package_uri(uri: str, prefix_path: str) -> pathlib.Path | None:
    """``package://PKG/REST`` as an ament-aware viewer resolves it (RViz: ament_index's
    share directory of PKG, the first prefix whose index lists it); None when none does."""
    package, _, rest = uri.removeprefix("package://").partition("/")
    for prefix in filter(None, prefix_path.split(os.pathsep)):
        if (pathlib.Path(prefix) / "share" / "ament_index" / "resource_index" / "packages" / package).is_file():
            return pathlib.Path(prefix) / "share" / package / rest
    return None


@pytest.mark.parametrize("name", ROBOTS)
def test_every_mesh_of_the_urdf_resolves_through_the_ament_index_setup_bash_makes(name):
    """setup.bash puts the cmeel wheels' prefix on AMENT_PREFIX_PATH: example-robot-data's
    package:// meshes resolve to files, as in a ROS install."""
    meshes = [m.get("filename") for m in ET.fromstring(pair_urdf(pair(name))).iter("mesh")]
    assert meshes or name == "nao_t14_urdf"  # the NAO URDF has no meshes (their licence)
    for uri in meshes:
        assert uri.startswith("package://"), uri
        path = resolve_package_uri(uri, os.environ["AMENT_PREFIX_PATH"])
        assert path is not None and path.is_file(), (uri, path)
