"""Inertia conversions: round trips through units and frames, and world-frame agreement."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from hypothesis import given, settings

from nao_coop_kinematics.model.config_io import load_robot_config
from nao_coop_kinematics.model.inertia import mdh_to_nao_link, nao_link_to_mdh, pinocchio_to_table5, table5_to_pinocchio
from nao_coop_kinematics.model.model import build_model, nao_link_transforms
from nao_coop_kinematics.model.nao_description import nao_forward_kinematics
from nao_coop_kinematics.model.units import from_si

from .strategies import configurations


def test_urdf_inertias_round_trip_through_the_mdh_frames(config):
    for link, x_j in zip(config.nao_links, nao_link_transforms(config)):
        mass, com, inertia = mdh_to_nao_link(nao_link_to_mdh(link, x_j), x_j)
        assert mass == link.mass
        np.testing.assert_allclose(com, link.com, atol=1e-15)
        np.testing.assert_allclose(inertia, link.inertia_com, atol=1e-18)


def test_table5_round_trips_from_paper_units_to_pinocchio_and_back(config, robot_yaml_text):
    import yaml

    printed = yaml.safe_load(robot_yaml_text)["paper_table5"]["columns"]
    for column, row in zip(config.table5, printed):
        back = pinocchio_to_table5(table5_to_pinocchio(column), column.link)
        assert np.isclose(from_si(back.mass, "g", "mass"), row["mass"], rtol=1e-12)
        np.testing.assert_allclose(
            [from_si(v, "g mm", "first_moment") for v in back.first_moment], row["first_moment"], rtol=1e-9, atol=1e-9
        )
        xx, xy, xz, yy, yz, zz = row["inertia"]
        got = back.inertia_origin / 1e-9  # kg m^2 -> g mm^2
        np.testing.assert_allclose(got, [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]], rtol=1e-9, atol=1e-6)


def test_paper_literal_places_table5_in_the_mdh_frames():
    config = load_robot_config(inertia_source="paper_literal")
    model = build_model(config)
    assert np.isclose(model.inertias[1].mass, 0.06996)
    # literal first moments put the centre of mass a fraction of a millimetre from the joint
    assert np.linalg.norm(model.inertias[1].lever) < 1e-3
    assert np.isclose(model.inertias[5].mass, 0.33306)
    assert model.inertias[10].mass == 0.0
    assert np.isclose(model.inertias[6].mass, model.inertias[1].mass)


@settings(max_examples=40, deadline=None)
@given(q=configurations)
def test_world_mass_com_inertia_from_source_equal_the_mdh_model(config, model, q):
    """Each body in frame 0: from NAO's data and FK directly, or from the Pinocchio model."""
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    nao = nao_forward_kinematics(config.nao_joints, config.to_nao(q))
    for j, link in enumerate(config.nao_links, start=1):
        rotation, origin = nao[j - 1][:3, :3], nao[j - 1][:3, 3]
        com_world = rotation @ link.com + origin
        inertia_world = rotation @ link.inertia_com @ rotation.T
        body = data.oMi[j].act(model.inertias[j])
        assert np.isclose(body.mass, link.mass)
        np.testing.assert_allclose(body.lever, com_world, atol=1e-14)
        np.testing.assert_allclose(body.inertia, inertia_world, atol=1e-16)
