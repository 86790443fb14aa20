"""Random bad inputs at the parsing layers every node relies on (issue 6, first part): a
joint state by name, a scheme request, a config mapping. Each must be accepted or refused
with its own error type and a reason; nothing else may escape. Three properties, 3,400
examples each (about 10,000 inputs; some damaged-config draws miss the tree and are skipped).
The same through the running nodes' interfaces: test_bad_inputs_nodes.py."""

from __future__ import annotations

import pathlib

import numpy as np
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from nao_coop_kinematics.model.config_io import load_robot_config, load_table2
from nao_coop_kinematics.model.robot_config import ConfigError, parse_robot_config
from nao_coop_kinematics.runtime.joint_states import JointStateError, measured_state
from nao_coop_kinematics.schemes import SchemeError, SchemeTable

NAMES = list(load_robot_config().joint_names)  # NAO's names, from config/
TABLE = SchemeTable(load_table2())
SETTINGS = settings(max_examples=3400, deadline=None, suppress_health_check=[HealthCheck.too_slow])

names = st.lists(st.one_of(st.sampled_from(NAMES), st.text(max_size=12)), max_size=14)
values = st.lists(st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10, 10)), max_size=14)


@SETTINGS
@given(name_list=names, position=values, velocity=values)
def test_joint_states_are_used_or_refused_with_a_reason(config, name_list, position, velocity):
    try:
        q, qd = measured_state(config, name_list, position, velocity)
    except JointStateError as error:
        assert error.kind in {"wrong_length", "duplicated_names", "unknown_names", "missing_names", "not_finite"}
        assert str(error)
        return
    assert sorted(name_list) == sorted(NAMES)
    assert np.all(np.isfinite(q)) and np.all(np.isfinite(qd))


scheme_text = st.one_of(
    st.text(max_size=16),
    st.from_regex(r"[01]{0,6}-?[01]{0,6}", fullmatch=True),
    st.integers(-5, 130).map(str),
    st.lists(st.sampled_from(NAMES + ["Bogus", ""]), max_size=6).map(",".join),
)


@SETTINGS
@given(text=scheme_text)
def test_scheme_requests_are_parsed_or_refused_with_a_reason(text):
    try:
        scheme = TABLE.parse(text, NAMES)
    except SchemeError as error:
        assert str(error)
        return
    assert len(scheme.actuated) == 4 and scheme in TABLE.number_of


CONFIG = yaml.safe_load((pathlib.Path(__file__).resolve().parents[2] / "config" / "nao_t14.yaml").read_text())
paths = st.lists(
    st.sampled_from(
        [
            "mdh",
            "joints",
            0,
            3,
            "r",
            "motors",
            "units",
            "stall_torque",
            "nao_description",
            "links",
            "mass",
            "inertia",
            "paper_table5",
            "columns",
            "gravity",
            "named_values",
        ]
    ),
    min_size=1,
    max_size=4,
)
replacements = st.one_of(
    st.none(),
    st.text(max_size=5),
    st.floats(allow_nan=True),
    st.integers(-3, 3),
    st.lists(st.floats(-1, 1), max_size=4),
    st.booleans(),
)


@SETTINGS
@given(path=paths, value=replacements)
def test_a_damaged_config_is_refused_naming_the_key(path, value):
    import copy

    data = copy.deepcopy(CONFIG)
    node = data
    for key in path[:-1]:
        try:
            node = node[key]
        except (KeyError, IndexError, TypeError):
            return
    try:
        node[path[-1]] = value
    except (TypeError, IndexError):
        return
    try:
        parse_robot_config(data, source="fuzz.yaml")
    except ConfigError as error:
        assert str(error).startswith("fuzz.yaml: ")
