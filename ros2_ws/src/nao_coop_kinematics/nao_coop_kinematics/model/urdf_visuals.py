"""A URDF's ``<visual>`` shapes as a viewer takes them: per link, the shape's pose on the link,
its kind and sizes, and for a mesh its URI as the URDF writes it (``package://...``, which RViz
and Foxglove resolve; setup.bash puts example-robot-data's prefix on AMENT_PREFIX_PATH).

Read from the XML rather than through Pinocchio's geometry model: that one loads every mesh into
a collision structure (2-4 s for two SO-101s or Baxter, measured 2026-12-21) and keeps only the
resolved file path, while a marker needs the URI alone. The links' poses stay Pinocchio's
(:mod:`nao_coop_kinematics.viz.pair_scene`). Pure.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

SHAPES = ("mesh", "box", "cylinder", "sphere")


@dataclass(frozen=True)
class Visual:
    """One ``<visual>`` of a link.

    link: the link's name. origin: the shape's 4x4 pose in the link's frame. kind: one of
    :data:`SHAPES`. size: a mesh's scale, a box's sides, a cylinder's (radius, length) or a
    sphere's (radius,) [m]. uri: a mesh's filename as written, else "".
    """

    link: str
    origin: np.ndarray
    kind: str
    size: tuple[float, ...]
    uri: str = ""


def _numbers(text: str | None, count: int, default: float, where: str) -> tuple[float, ...]:
    if text is None:
        return (default,) * count
    try:
        values = tuple(float(v) for v in text.split())
    except ValueError:
        raise ValueError(f"{where}: {text!r} is not {count} numbers") from None
    if len(values) != count or not all(np.isfinite(values)):
        raise ValueError(f"{where}: {text!r} is not {count} finite numbers")
    return values


def _origin(visual: ET.Element, where: str) -> np.ndarray:
    origin = visual.find("origin")
    xyz = _numbers(None if origin is None else origin.get("xyz"), 3, 0.0, f"{where} origin xyz")
    rpy = _numbers(None if origin is None else origin.get("rpy"), 3, 0.0, f"{where} origin rpy")
    return pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.array(xyz)).homogeneous


def _shape(geometry: ET.Element, where: str) -> tuple[str, tuple[float, ...], str] | None:
    for kind in SHAPES:
        shape = geometry.find(kind)
        if shape is None:
            continue
        if kind == "mesh":
            uri = shape.get("filename", "")
            if not uri:
                raise ValueError(f"{where}: a mesh without a filename")
            return kind, _numbers(shape.get("scale"), 3, 1.0, f"{where} mesh scale"), uri
        if kind == "box":
            return kind, _numbers(shape.get("size"), 3, 0.0, f"{where} box size"), ""
        radius = _numbers(shape.get("radius"), 1, 0.0, f"{where} {kind} radius")
        if kind == "sphere":
            return kind, radius, ""
        return kind, radius + _numbers(shape.get("length"), 1, 0.0, f"{where} cylinder length"), ""
    return None  # a shape no viewer marker draws (a capsule...): left out


def urdf_visuals(urdf: str) -> list[Visual]:
    """Every link's visuals, in the URDF's order.

    Args:
        urdf: the URDF's text.

    Returns:
        The visuals; shapes other than :data:`SHAPES` are left out.

    Raises:
        ValueError: the XML does not parse, or a visual's numbers are not numbers (one line).
    """
    try:
        root = ET.fromstring(urdf)
    except ET.ParseError as error:
        raise ValueError(f"the URDF does not parse: {error}") from None
    out = []
    for link in root.iter("link"):
        name = link.get("name", "")
        for k, visual in enumerate(link.findall("visual")):
            where = f"link {name!r} visual {k}"
            geometry = visual.find("geometry")
            shape = None if geometry is None else _shape(geometry, where)
            if shape is not None:
                out.append(Visual(name, _origin(visual, where), *shape))
    return out
