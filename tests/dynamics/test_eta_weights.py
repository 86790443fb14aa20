"""model/eta_weights.py: the paper's eta weighs every joint alike; the Joule variant takes each
motor's omega_0 / (tau_stall n^2) where the description has it, else the URDF's velocity over
effort limit, and then says it is relative."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from kinematics.robots import pair

from nao_coop_dynamics.model.eta_weights import PAPER_TEXT, eta_unit, eta_variant
from nao_coop_kinematics.model.robot_description import MotorSpec


def test_the_papers_eta_weighs_every_joint_alike():
    p = pair("so101_pair")
    variant = eta_variant(p, "paper")
    assert variant.text == PAPER_TEXT and np.all(variant.weights == 1.0) and len(variant.weights) == p.n


def test_without_motor_data_the_weights_come_from_the_urdf_limits_and_say_so():
    p = pair("so101_pair")  # its motors give peak and nominal torques only
    variant = eta_variant(p, "joule")
    np.testing.assert_allclose(variant.weights, p.velocity / p.effort)
    assert variant.text.startswith("joule (relative)") and "every joint" in variant.text


def test_motor_data_gives_the_joule_heat_per_squared_torque():
    p = pair("so101_pair")
    motor = MotorSpec(peak_torque=2.9, nominal_torque=1.0, stall_torque=0.05, no_load_speed=800.0, gear_ratio=345.0)
    first = p.joint_names[0]
    described = dataclasses.replace(p.description, motors={**p.description.motors, first: motor})
    variant = eta_variant(dataclasses.replace(p, description=described), "joule")
    assert variant.weights[0] == pytest.approx(800.0 / (0.05 * 345.0**2))
    np.testing.assert_allclose(variant.weights[1:], (p.velocity / p.effort)[1:])
    assert "9 of 10 joints" in variant.text
    every = dataclasses.replace(p.description, motors={"default": motor})
    assert eta_variant(dataclasses.replace(p, description=every), "joule").text.endswith("[J]")


def test_an_unknown_variant_is_refused():
    with pytest.raises(ValueError, match="unknown eta variant 'watts'"):
        eta_variant(pair("so101_pair"), "watts")


def test_eta_units_follow_the_variant():
    assert eta_unit("paper: integral of tau^T tau dt (eq. 48)") == "N^2 m^2 s"
    assert eta_unit("joule: integral of sum_j w_j tau_j^2 dt, w_j = omega_0 / (tau_stall n^2) of each motor [J]") == "J"
    assert eta_unit("joule (relative): ... 10 of 12 joints") == "relative"
