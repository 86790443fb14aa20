"""The model's summary (summary.py): its figures are the config's and the model's."""

from __future__ import annotations

import json

import numpy as np
import pytest

from nao_coop_kinematics.analysis.summary import format_summary, model_summary


@pytest.fixture(scope="module")
def summary(config, model):
    return model_summary(config, model)


def test_the_summary_is_plain_data_of_the_config(config, model, summary):
    assert json.loads(json.dumps(summary)) == summary
    assert summary["nq"] == 10 and len(summary["joints"]) == 10
    masses = [joint["link_mass"] for joint in summary["joints"]]
    assert summary["total_mass"] == pytest.approx(sum(masses))
    for joint, nao, motor in zip(summary["joints"], config.nao_joints, config.motors):
        assert joint["name"] == nao.name and joint["peak_torque"] == motor.stall_torque * motor.reduction
        low, high = joint["range_mdh"]
        assert low < high
        # the MDH range is NAO's through the angle convention
        ends = sorted(config.nao_offset[joint["j"] - 1] + config.nao_sign[joint["j"] - 1] * np.array([low, high]))
        np.testing.assert_allclose(ends, joint["range_nao"], atol=1e-12)


def test_the_arms_mirror_each_other(summary):
    right, left = summary["joints"][:5], summary["joints"][5:]
    for a, b in zip(right, left):
        assert a["link_mass"] == pytest.approx(b["link_mass"]) and a["peak_torque"] == b["peak_torque"]


def test_the_text_has_one_line_per_joint(summary):
    text = format_summary(summary)
    lines = text.splitlines()
    assert lines[0].startswith("NAO T14 dual-arm model") and len(lines) == 8 + 10
    for joint, line in zip(summary["joints"], lines[8:]):
        assert joint["name"] in line and f"{joint['link_mass']:.5f}" in line
