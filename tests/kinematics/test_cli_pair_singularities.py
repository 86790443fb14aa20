"""``nao-coop singularities --robot R`` (cli/pair_singularities.py): the record, the table, and
the sampling options refused for the paper model's Table 3."""

from __future__ import annotations

import json

from cli_runner import runner

from nao_coop_kinematics.cli.main import main

run = runner(main)


def test_the_record_and_the_table(capsys):
    code, out, _ = run(capsys, "singularities", "--robot", "so101_pair", "--samples", "12", "--format", "json")
    record = json.loads(out)
    assert code == 0 and record["samples"] == 12 and len(record["schemes"]) == 209
    shares = [r["parallel_share"] for r in record["schemes"]]
    assert shares == sorted(shares, reverse=True) and len(record["serial_worst_q"]) == 10
    code, out, _ = run(capsys, "singularities", "--robot", "so101_pair", "--samples", "5")
    assert code == 0 and out.startswith("so101_pair: 5 random configurations (seed 1)")


def test_the_sampling_options_are_refused_for_table_3(capsys):
    code, out, err = run(capsys, "singularities", "--samples", "5")
    assert code == 2 and out == "" and "Table 3 is NAO's" in err
