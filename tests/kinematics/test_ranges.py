"""Angles outside NAO's ranges: one line per joint, naming it, its value and its range."""
from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_kinematics.ranges import config_warnings, out_of_range

NAMES = [f"J{j}" for j in range(10)]
LOWER, UPPER = -np.ones(10), np.ones(10)


@given(inside=st.lists(st.floats(-1, 1), min_size=10, max_size=10),
       outside=st.sets(st.integers(0, 9)), sign=st.sampled_from([-1.0, 1.0]))
def test_one_line_per_joint_out_of_range(inside, outside, sign):
    values = np.array(inside)
    values[list(outside)] = sign * 1.5
    lines = out_of_range(NAMES, values, LOWER, UPPER, what="--q")
    assert len(lines) == len(outside)
    for line, j in zip(lines, sorted(outside)):
        assert f"--q: J{j} (joint {j + 1}) = {sign * 1.5:.4f} rad" in line and "[-1.0000, 1.0000]" in line
    assert out_of_range(NAMES, values, LOWER, UPPER, joints=[j for j in range(10) if j not in outside]) == []


def test_config_ranges_are_nao_angles(config):
    lower = np.array([joint.lower for joint in config.nao_joints])
    assert config_warnings(config, config.from_nao(lower)) == []
    q_nao = lower.copy()
    q_nao[3] -= 0.1
    lines = config_warnings(config, config.from_nao(q_nao))
    assert len(lines) == 1 and config.joint_names[3] in lines[0] and f"{q_nao[3]:.4f}" in lines[0]


def test_draw_warns_by_joint(config, tmp_path, capsys):
    from nao_coop_kinematics.cli import main

    q_nao = np.array([0.2, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0])
    q_nao[4] = config.nao_joints[4].upper + 0.3
    assert main(["draw", "--angles", "nao", "--q", *map(str, q_nao), "--out", str(tmp_path / "a.png")]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"--q: {config.joint_names[4]} (joint 5)" in err[0]
