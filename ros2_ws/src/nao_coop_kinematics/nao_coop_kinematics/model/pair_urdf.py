"""A described pair's URDF for other tools (RViz, MuJoCo, a scene): the reduced tree that the
models are built from (held joints folded into fixed origins, model/urdf_reduction.py) plus the
held object, a link fixed to the first tip at the grasp's pose with the description's mass,
centre of mass and inertia. Its dynamics are the pair model's (tests/kinematics/test_pair_urdf.py).
Pure: :func:`pair_urdf` returns the XML text.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

from nao_coop_kinematics.model.arm_pair import ArmPair
from nao_coop_kinematics.model.urdf import inertial

OBJECT_LINK = "held_object"


def _numbers(values) -> str:
    return " ".join(f"{float(v):.17g}" for v in values)


def pair_urdf(pair: ArmPair) -> str:
    """The reduced URDF of ``pair`` with its object.

    Raises:
        ValueError: the URDF already has a link named like the object's.
    """
    root = ET.fromstring(pair.reduced.urdf)
    if any(link.get("name") == OBJECT_LINK for link in root.iter("link")):
        raise ValueError(f"the URDF already has a link {OBJECT_LINK!r}")
    spec, pose = pair.description.object, np.asarray(pair.description.grasp.object_in_first, float)
    link = ET.SubElement(root, "link", name=OBJECT_LINK)
    inertial(link, spec.mass, spec.com, np.eye(3), spec.inertia, digits=17)
    joint = ET.SubElement(root, "joint", name=f"{OBJECT_LINK}_fixed", type="fixed")
    ET.SubElement(joint, "parent", link=pair.reduced.tips[0])
    ET.SubElement(joint, "child", link=OBJECT_LINK)
    ET.SubElement(joint, "origin", xyz=_numbers(pose[:3]), rpy=_numbers(pose[3:]))
    ET.indent(root)
    return ET.tostring(root, encoding="unicode") + "\n"
