"""The plain-language analysis (verdict, margins) and the analyze command's text, on the
configurations of Table 3, whose singularities are known."""

from __future__ import annotations

import numpy as np
import pytest

from nao_coop_kinematics.analysis.margins import nearest, singularity_margins
from nao_coop_kinematics.analysis.singularities import analyze
from nao_coop_kinematics.analysis.table3 import ROWS, row_configuration
from nao_coop_kinematics.analysis.verdict import NEAR, figures, format_analysis, verdict
from nao_coop_kinematics.cli.main import main, status_record
from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.schemes import SchemeTable

Q = ["0.1", "0.5", "0.2", "0.8", "0", "0.1", "2.5", "-0.2", "-0.8", "0"]
AT = 1e-6


def _analysed(config, model, row):
    q = row_configuration(row, config)
    scheme = SchemeTable(load_table2()).printed[row.paper_number]
    chain = ClosedChain(with_grasp(model, q, None))
    record = {
        "mask": scheme.mask,
        "paper_number": row.paper_number,
        "closure_residual": chain.residual(q),
        "actuated": scheme.joint_numbers,
        **status_record(analyze(chain, q, scheme)),
    }
    return record, singularity_margins(chain, q, scheme)


@pytest.mark.parametrize("index", range(len(ROWS)))
def test_margins_vanish_at_the_detected_singularities(config, model, index):
    record, margins = _analysed(config, model, ROWS[index])
    assert all(m >= 0 for m in margins.values())
    for arm in ("right", "left"):
        assert (margins[f"serial {arm} arm"] < AT) == (arm in record["serial_singular_arms"])
    assert (margins["constraint"] < AT) == record["constraint_singular"]
    if record["J_act_by_least_squares"] or record["rank_global_wrenches"] < 6:
        assert margins["actuation"] < AT
    if record["kind"] == "regular":
        assert min(margins.values()) > AT


@pytest.mark.parametrize("index", range(len(ROWS)))
def test_verdict_names_the_kind_and_the_nearest_singularity(config, model, index):
    record, margins = _analysed(config, model, ROWS[index])
    text = verdict(record, margins)
    kind, margin = nearest(margins)
    if record["kind"] == "regular":
        assert f"nearest singularity: {kind} at margin {margin:.2g}" in text
    else:  # every kind at zero margin is named, the nearest among them
        named = text.split("zero margin: ")[1].split(", ")
        assert kind in named and all(margins[k] < 1e-6 for k in named)
    first = text.split(":")[0]
    expected = {
        "regular": "near a singularity" if margin < NEAR else "regular",
        "serial": "serial singularity of the",
        "actuation": "actuation singularity",
        "constraint": "constraint singularity",
    }[record["kind"]]
    assert first.startswith(expected.split(":")[0])
    if record["Jp_NGp"] == "!=0":
        assert "loss of stiffness" in text


def test_every_figure_has_a_meaning(config, model):
    record, margins = _analysed(config, model, ROWS[0])
    rows = figures(record, margins)
    assert all(name and value and meaning for name, value, _, meaning in rows)
    assert sum(name.startswith("margin:") for name, *_ in rows) == len(margins)
    text = format_analysis(record, margins)
    assert text.splitlines()[0] == verdict(record, margins) and text.splitlines()[1] == ""


def test_regular_wording_with_a_large_margin():
    record = {"kind": "regular", "dof": 4, "actuated": [1, 3, 6, 10], "Jp_NGp": "{}", "serial_singular_arms": []}
    text = verdict(record, {"actuation": 0.5, "serial left arm": 0.03})
    assert text.startswith("regular: the 4 actuated joints (1 3 6 10) control the object's 4 degrees of freedom")
    assert "nearest singularity: serial left arm at margin 0.03" in text
    assert verdict(record, {"actuation": 1e-3}).startswith("near a singularity")


def test_analyze_prints_the_verdict_first_and_warns_by_joint(capsys, config):
    assert main(["analyze", "--scheme", "41", "--q", *Q]) == 0
    out, err = capsys.readouterr()
    assert out.splitlines()[0].startswith(("regular", "near a singularity")) and "nearest singularity" in out
    assert "closure residual" in out and "m, rad" in out and err == ""
    q_nao = config.to_nao(np.array(Q, dtype=float))
    q_nao[0] = config.nao_joints[0].upper + 0.2  # joints 1 and 7 outside NAO's ranges
    q_nao[6] = config.nao_joints[6].lower - 0.2
    assert main(["analyze", "--scheme", "41", "--angles", "nao", "--q", *map(str, q_nao)]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and "--q: RShoulderPitch = " in err[0] and "--q: LShoulderRoll = " in err[1]
    assert all("outside NAO's range" in line for line in err)


def test_analyze_json_keeps_the_keys(capsys):
    assert main(["analyze", "--scheme", "41", "--q", *Q, "--format", "json"]) == 0
    import json

    record = json.loads(capsys.readouterr().out)
    assert {"mask", "paper_number", "closure_residual", "min_sigma_dep", "Jp_NGp", "kind"} <= set(record)
    assert np.isfinite(record["min_sigma_dep"])
