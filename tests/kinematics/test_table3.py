"""Table 3's rows as data (table3.py): the printed schemes are Table 2's, the conditions are imposed."""

from __future__ import annotations

import numpy as np
import pytest

from nao_coop_kinematics.analysis.singularities import s_joint_on_base_axis_angle
from nao_coop_kinematics.analysis.table3 import ROWS, base_equal_elbow_yaw, row_configuration
from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.schemes import SchemeTable, parse_mask

TABLE = SchemeTable(load_table2())


@pytest.mark.parametrize("row", ROWS, ids=lambda r: f"{r.name} no. {r.paper_number}")
def test_each_row_s_scheme_has_its_printed_number(row):
    assert TABLE.number(parse_mask(row.paper_mask)) == row.paper_number
    assert row.paper_Jp_NGp in {"{}", "=0", "!=0"} and 1 <= row.paper_rank_J_act <= 4


@pytest.mark.parametrize("row", ROWS, ids=lambda r: f"{r.name} no. {r.paper_number}")
def test_a_row_s_configuration_is_seeded_and_changes_only_its_condition(config, row):
    generic = np.random.default_rng(2014).uniform(config.lower_mdh, config.upper_mdh)
    q = row_configuration(row, config)
    np.testing.assert_array_equal(q, row_configuration(row, config))
    changed = set(np.flatnonzero(q != generic))
    assert changed <= {0, 1, 2, 3, 5, 6}, changed
    if row.condition == "generic configuration":
        assert not changed


def test_the_conditions_hold(config):
    by_condition = {row.name: row_configuration(row, config) for row in ROWS}
    assert by_condition["Serial Singularity 1"][3] == 0.0
    assert by_condition["Actuation Singularity 1"][5] == by_condition["Actuation Singularity 1"][0]
    q = by_condition["Actuation Singularity 2"]
    assert q[5] == q[0] and q[2] == np.pi / 2
    left = s_joint_on_base_axis_angle(config.mdh[7].d, config.mdh[7].r)
    assert by_condition["Serial Singularity 2"][6] == left
    constraint = [row_configuration(row, config) for row in ROWS if row.name == "Constraint Singularity"]
    right = s_joint_on_base_axis_angle(config.mdh[2].d, config.mdh[2].r)
    assert sorted(q[1] for q in constraint) == pytest.approx([right - np.pi, right])  # both geometric branches
    assert all(q[6] == left for q in constraint)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_the_elbow_yaw_sign(config, sign):
    q = np.zeros(10)
    q[0] = 0.4
    base_equal_elbow_yaw(sign)(q, config)
    assert q[5] == 0.4 and q[2] == sign * np.pi / 2
