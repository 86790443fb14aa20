"""``nao-coop solve``: JSON shape, the known configuration among the branches, range
warnings by joint, bad input in one line (exit 2)."""

from __future__ import annotations

import argparse
import json

import numpy as np
import pytest

from nao_coop_kinematics.cli import main as cli_main
from nao_coop_kinematics.cli import solve as solve_command
from nao_coop_kinematics.cli.support import run
from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.schemes import parse_mask


def _run(capsys, *argv):
    parser = cli_main.build_parser()
    commands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    if "solve" not in commands.choices:  # until nao-coop's parser registers it
        solve_command.register(commands)
    code = run(parser, list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_json_branches_hold_the_grasp_itself(capsys, config, model):
    grasp_nao = np.array(solve_command.default_grasp_nao())
    grasp = config.from_nao(grasp_nao)
    scheme = parse_mask("10100-10001")
    actuated = [str(v) for v in grasp[scheme.actuated]]
    code, out, err = _run(capsys, "solve", "--scheme", "41", "--actuated", *actuated, "--format", "json")
    assert code == 0 and err == ""
    data = json.loads(out)
    assert data["scheme"] == "10100-10001" and np.allclose(data["grasp"], grasp)
    chain = ClosedChain(with_grasp(model, grasp, None))
    assert data["branches"]
    for branch in data["branches"]:
        assert set(branch) >= {"q", "residual", "margin"} and len(branch["q"]) == 10
        assert chain.residual(np.array(branch["q"])) < 1e-10 and branch["margin"] >= 0
    assert min(np.max(np.abs(np.array(b["q"]) - grasp)) for b in data["branches"]) < 1e-6


def test_nao_angles_and_range_warnings(capsys, config):
    scheme = parse_mask("10100-10001")
    grasp_nao = np.array(solve_command.default_grasp_nao())
    actuated = grasp_nao[scheme.actuated].copy()
    actuated[1] = config.nao_joints[2].upper + 0.1  # joint 3 outside its range
    code, out, err = _run(capsys, "solve", "--scheme", "41", "--angles", "nao", "--actuated", *map(str, actuated))
    lines = err.strip().splitlines()
    assert lines and "warning: --actuated: RElbowYaw = " in lines[0] and len(lines) >= 1
    assert code in (0, 1)  # the closure may have no solution out there
    if code == 0:
        assert "closure branch" in out.splitlines()[0] and " 3 RElbowYaw" in out


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["--scheme", "41", "--actuated", "0", "0", "0"], "4 joint values"),
        (["--scheme", "41", "--actuated", "0", "0", "0", "x"], "must be numbers"),
        (["--scheme", "41", "--actuated", "0", "0", "0", "nan"], "must be finite"),
        (["--scheme", "41", "--actuated", "0", "0", "0", "0", "--starts", "8"], "at least 32"),
        (["--scheme", "99999", "--actuated", "0", "0", "0", "0"], "Table 2"),
        (["--scheme", "41", "--actuated", "0", "0", "0", "0", "--grasp", "1", "2"], "10 joint values"),
    ],
)
def test_bad_input_is_one_line_exit_2(capsys, argv, fragment):
    code, out, err = _run(capsys, "solve", *argv)
    assert code == 2 and out == "" and fragment in err and len(err.strip().splitlines()) == 1
