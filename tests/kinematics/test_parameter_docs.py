"""runtime/parameter_docs.py: a schema as a markdown table, put between its markers."""

from __future__ import annotations

import pytest

from nao_coop_kinematics.runtime.parameter_docs import begin_marker, end_marker, parameter_table, replace_tables
from nao_coop_kinematics.runtime.parameter_schema import Robot, parse_schema

B, E = begin_marker("node"), end_marker("node")
SCHEMA = parse_schema(
    {
        "node": {
            "kp": {"type": "double", "default_value": 400.0, "description": "gain | [1/s^2]"},
            "grasp": {
                "type": "double_array",
                "default_value": {"fill": 0.0, "size": "n_joints"},
                "read_only": True,
                "validation": {"fixed_size<>": ["n_joints"], "element_bounds<>": [-1.0, 1.0]},
            },
            "topics": {"type": "string_array"},
        }
    },
    "node.yaml",
).resolve(Robot({"n_joints": 2}), {"topics": ["a"]})


def test_a_row_per_parameter_in_order():
    lines = parameter_table(SCHEMA, {"grasp"}).splitlines()
    assert len(lines) == 2 + 3 and lines[0].startswith("| parameter |")
    assert lines[2] == "| `kp` | double | `400.0` |  |  | gain \\| [1/s^2] |"
    assert (
        lines[3] == "| `grasp` (shared) | double_array | `[0.0, 0.0]` | n_joints = 2 values; each in [-1, 1] | yes |  |"
    )
    assert "set by the node" in lines[4]


# event -> outcome: the text between the markers is replaced, the rest kept; no markers: named
@pytest.mark.parametrize(
    "text, expected",
    [
        (
            f"a\n{begin_marker('node')}\nold\n{end_marker('node')}\nb",
            f"a\n{begin_marker('node')}\nT\n{end_marker('node')}\nb",
        ),
        (f"{B}{E}", f"{B}\nT\n{E}"),
        ("no markers", ValueError),
    ],
)
def test_tables_go_between_their_markers(text, expected):
    if expected is ValueError:
        with pytest.raises(ValueError, match="parameters:node"):
            replace_tables(text, {"node": "T"})
        return
    assert replace_tables(text, {"node": "T"}) == expected
    assert replace_tables(expected, {"node": "T"}) == expected  # idempotent
