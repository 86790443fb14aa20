"""analysis/pair_census.py: the mobility found, the census of C(N, m) schemes, NAO's verdicts
from its URDF equal to the paper model's census (analysis/census.py), invariant when the
joints are renamed, symmetric under the left/right mirror where the robot is."""

from __future__ import annotations

import dataclasses
import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from nao_coop_kinematics.analysis.census import admissibility
from nao_coop_kinematics.analysis.pair_census import MobilityError, mobility, pair_census
from nao_coop_kinematics.closure.pair_constraint import constraint_jacobian, numeric_rank, scaled
from nao_coop_kinematics.model.arm_pair import build_arm_pair
from nao_coop_kinematics.model.config_io import load_robot_config
from nao_coop_kinematics.model.model import build_model
from nao_coop_kinematics.model.robot_description import TreeSource, parse_description
from nao_coop_kinematics.model.urdf import robot_urdf

from .robots import description, pair

OBJECT = {"mass": 0.1, "com": [0, 0, 0], "inertia": [1e-4, 0, 0, 1e-4, 0, 1e-4]}
EXPECTED_M = {"so101_pair": 4, "ur5_pair": 6, "baxter": 8, "g1": 8, "talos": 8}


@pytest.fixture(scope="module")
def nao_from_urdf(tmp_path_factory):
    path = tmp_path_factory.mktemp("nao") / "nao.urdf"
    path.write_text(robot_urdf(load_robot_config()))
    data = {"name": "nao_urdf", "source": {"urdf": str(path), "base": "torso", "tips": ["r_wrist", "l_wrist"]}}
    return build_arm_pair(parse_description({**data, "grasp": {"object": [0] * 6}, "object": OBJECT}, "nao.yaml"))


@pytest.mark.parametrize("name", sorted(EXPECTED_M))
def test_the_mobility_is_found_and_every_scheme_judged(name):
    census = pair_census(pair(name))
    m = census.mobility.m
    assert m == EXPECTED_M[name] and census.mobility.rank == 6
    assert len(census.verdicts) == math.comb(pair(name).n, m)
    assert all(v.reason for v in census.verdicts if not v.admissible)
    assert all(not v.reason for v in census.verdicts if v.admissible)


def test_nao_from_its_urdf_has_the_paper_models_census(nao_from_urdf):
    config = load_robot_config()
    paper = admissibility(build_model(config), config.lower_mdh, config.upper_mdh)
    ours = {v.actuated: v for v in pair_census(nao_from_urdf).verdicts}
    assert len(ours) == len(paper) == 210
    for scheme, verdict in paper.items():
        assert ours[tuple(scheme.actuated)].admissible == verdict.admissible, scheme.mask
    assert sum(v.admissible for v in ours.values()) == 139


def test_the_free_motion_is_named_by_the_joints_on_its_axis(nao_from_urdf):
    """The paper's A1A2 (the two shoulders' pitch axis) for a scheme that actuates neither pitch."""
    verdicts = {v.actuated: v for v in pair_census(nao_from_urdf).verdicts}
    assert verdicts[(1, 2, 3, 4)].reason == "free rotation about the axis of RShoulderPitch, LShoulderPitch"


def renamed(name: str):
    """The same robot with every chain joint renamed (its URDF rewritten)."""
    d = description(name)
    reduced = pair(name).reduced
    root = ET.fromstring(reduced.urdf)
    for joint in root.iter("joint"):
        if joint.get("name") in reduced.joints:
            joint.set("name", "x_" + joint.get("name")[::-1])
    return root, d


def test_renaming_the_joints_changes_no_verdict(tmp_path):
    root, d = renamed("so101_pair")
    path = tmp_path / "renamed.urdf"
    path.write_text(ET.tostring(root, encoding="unicode"))
    tips = pair("so101_pair").reduced.tips
    initial = {"x_" + k[::-1]: v for k, v in d.initial.items()}
    other = dataclasses.replace(d, source=TreeSource(path, "pair_base", tips), held={}, initial=initial)
    a, b = pair_census(pair("so101_pair")), pair_census(build_arm_pair(other))
    assert [(v.actuated, v.admissible) for v in a.verdicts] == [(v.actuated, v.admissible) for v in b.verdicts]


def test_the_census_is_symmetric_under_the_mirror():
    """Two SO-101s facing each other: swapping the arms is a symmetry of the robot."""
    p = pair("so101_pair")
    verdicts = {v.actuated: v.admissible for v in pair_census(p).verdicts}
    n = p.n_first

    def mirror(actuated):
        return tuple(sorted((j + n) % p.n for j in actuated))

    assert all(verdicts[mirror(a)] == ok for a, ok in verdicts.items())


def test_a_special_pose_is_rank_deficient_but_the_mobility_is_generic():
    """Two SO-101s on one base in the same configuration: their twists span the same 5 dimensions
    (rank 5), while the mobility is found at random configurations (rank 6)."""
    d = description("so101_pair")
    same = dataclasses.replace(d.source, bases=(d.source.bases[0], d.source.bases[0]))
    p = build_arm_pair(dataclasses.replace(d, source=same))
    half = np.random.default_rng(2).uniform(p.lower[: p.n_first], p.upper[: p.n_first])
    q = np.concatenate([half, half])
    sigmas = np.linalg.svd(scaled(constraint_jacobian(p, p.model.createData(), q), p.length_scale), compute_uv=False)
    assert numeric_rank(sigmas) == 5
    assert mobility(p).rank == 6


def test_no_mobility_is_refused(tmp_path):
    """Two 2-joint arms: J_c of rank 4 = N, nothing left to actuate."""
    text = """<robot name="short">
      <link name="base"/><link name="a1"/><link name="a2"/><link name="b1"/><link name="b2"/>
      <joint name="ja1" type="revolute"><parent link="base"/><child link="a1"/><axis xyz="0 0 1"/>
        <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
      <joint name="ja2" type="revolute"><parent link="a1"/><child link="a2"/><origin xyz="0.1 0 0"/>
        <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
      <joint name="jb1" type="revolute"><parent link="base"/><child link="b1"/><origin xyz="0 0.3 0"/>
        <axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
      <joint name="jb2" type="revolute"><parent link="b1"/><child link="b2"/><origin xyz="0.1 0 0"/>
        <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
    </robot>"""
    path = tmp_path / "short.urdf"
    path.write_text(text)
    data = {"name": "short", "source": {"urdf": str(path), "base": "base", "tips": ["a2", "b2"]}}
    p = build_arm_pair(parse_description({**data, "grasp": {"object": [0] * 6}, "object": OBJECT}, "short.yaml"))
    with pytest.raises(
        MobilityError, match="short: mobility 0 .4 joints, J_c of rank 4.: the closed chain cannot move"
    ):
        mobility(p)
