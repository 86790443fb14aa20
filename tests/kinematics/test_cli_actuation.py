"""``nao-coop schemes --actuated K`` (cli/actuation.py): the census of the sets of K motors in
a table with its totals, JSON or CSV, all three the same records."""

from __future__ import annotations

import csv
import io
import json
from math import comb

import pytest

from nao_coop_kinematics.cli.actuation import actuated_scheme_records, format_actuated
from nao_coop_kinematics.cli.main import main


@pytest.fixture(scope="module")
def records(config, model):
    return actuated_scheme_records(config, model, 9, 4, 3)


def test_every_set_of_k_motors_once(records):
    assert len(records) == comb(10, 9) and len({r["mask"] for r in records}) == 10
    assert all(len(r["actuated"]) == 9 and r["mask"].replace("-", "").count("1") == 9 for r in records)
    # nine motors contain many admissible 4-motor schemes; the reason is given for the refused only
    assert all((r["reason"] is None or r["reason"] == "") == r["admissible"] for r in records)
    assert all(r["minimal_admissible"] > 0 for r in records if r["admissible"])


def test_json_and_csv_carry_the_records(records):
    assert json.loads(format_actuated(records, "json", 9, 4, 3)) == records
    rows = list(csv.DictReader(io.StringIO(format_actuated(records, "csv", 9, 4, 3))))
    assert [row["mask"] for row in rows] == [r["mask"] for r in records]
    assert [row["actuated"] for row in rows] == [" ".join(map(str, r["actuated"])) for r in records]
    assert list(rows[0]) == list(records[0])


def test_the_table_has_a_line_per_set_and_the_totals(records):
    text = format_actuated(records, "table", 9, 4, 3)
    lines = text.rstrip("\n").split("\n")
    assert lines[0].split()[:3] == ["class", "mask", "actuated"]
    assert sum(r["mask"] in line for line in lines for r in records) == len(records)
    admissible = sum(r["admissible"] for r in records)
    assert lines[-1].startswith(f"{len(records)} sets of 9 motors in ") and f": {admissible} admissible (" in lines[-1]
    assert "checked over 4 random closed configurations (seed 3)" in lines[-1]


def test_the_command_prints_the_census_and_refuses_distinct(capsys):
    assert main(["schemes", "--actuated", "10", "--samples", "3", "--format", "json"]) == 0
    (record,) = json.loads(capsys.readouterr().out)
    assert record["mask"] == "11111-11111" and record["actuated"] == list(range(1, 11))
    assert main(["schemes", "--actuated", "5", "--distinct"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err == "nao-coop: --distinct is Table 2's numbering, for --actuated 4 only\n"
