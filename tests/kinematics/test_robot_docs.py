"""docs/robots.md's census table is what tools/robot_census_table.py makes of the shipped robots."""

from __future__ import annotations

import importlib.util
import pathlib

TOOL = pathlib.Path(__file__).resolve().parents[2] / "tools" / "robot_census_table.py"


def test_the_census_table_is_current(capsys):
    spec = importlib.util.spec_from_file_location("robot_census_table", TOOL)
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    assert tool.main(["--check"]) == 0, capsys.readouterr().err
