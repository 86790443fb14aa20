"""``nao-coop draw --robot R`` (cli/pair_draw.py): a described robot's picture at its initial
configuration or at --q, a scheme coloured; the paper model's options, a wrong count of
values and a bad picture path refused in one line; an open loop or a joint past its limits
drawn with a warning."""

from __future__ import annotations

import pytest
from cli_runner import runner

from nao_coop_kinematics.cli.main import main
from nao_coop_kinematics.closure.pair_closure import closed_initial

from .robots import pair

PNG = b"\x89PNG\r\n\x1a\n"
ROBOT = ["--robot", "so101_pair"]

run = runner(main)


@pytest.fixture(scope="module")
def q_initial() -> list[str]:
    return [repr(float(v)) for v in closed_initial(pair("so101_pair")).q_initial]


def test_the_initial_configuration_is_drawn_without_q(tmp_path, capsys):
    out = tmp_path / "arms.png"
    code, printed, err = run(capsys, "draw", *ROBOT, "--out", str(out))
    assert code == 0 and out.read_bytes()[:8] == PNG and printed == f"wrote {out}\n"
    assert err == "nao-coop: so101_pair: drawn at its initial configuration (no --q)\n"


def test_a_closed_q_and_a_scheme_draw_without_a_warning(tmp_path, capsys, q_initial):
    out = tmp_path / "arms.svg"
    code, _, err = run(capsys, "draw", *ROBOT, "--q", *q_initial, "--scheme", "11000-10100", "--out", str(out))
    assert code == 0 and err == "" and b"<svg" in out.read_bytes()[:400]


def test_an_open_loop_and_the_limits_are_warnings(tmp_path, capsys, q_initial):
    far = ["9.0", *q_initial[1:]]
    code, _, err = run(
        capsys, "draw", *ROBOT, "--q", *far, "--scheme", "left_shoulder_pan", "--out", str(tmp_path / "a.png")
    )
    assert code == 0 and (tmp_path / "a.png").is_file()
    assert "left_shoulder_pan = 9.000 rad is outside its limits" in err and "does not close the loop (residual" in err


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["--grasp", *["0"] * 10], "--grasp is the paper model's"),
        (["--angles", "nao"], "--angles nao is the paper model's"),
        (["--params-file", "config/suite.yaml"], "--params-file is the paper model's"),
        (["--q", "0", "0", "0"], "--q needs 10 joint values, got 3"),
        (["--q", *["x"] * 10], "--q values must be numbers"),
        (["--scheme", "1100"], "mask '1100' has 4 digits for 10 joints"),
        (["--scheme", "no_such_joint"], "no joint 'no_such_joint'"),
    ],
)
def test_what_it_refuses_in_one_line(tmp_path, capsys, argv, fragment):
    out = tmp_path / "arms.png"
    code, printed, err = run(capsys, "draw", *ROBOT, *argv, "--out", str(out))
    assert code == 2 and printed == "" and fragment in err and err.count("\n") == 1, err
    assert not out.exists()


def test_a_picture_path_that_is_a_directory(tmp_path, capsys):
    code, _, err = run(capsys, "draw", *ROBOT, "--out", str(tmp_path))
    assert code == 2 and f"--out {tmp_path} is a directory" in err and err.count("\n") == 1
    code, _, err = run(capsys, "draw", *ROBOT, "--out", str(tmp_path / "missing" / "arms.png"))
    assert code == 2 and "cannot write" in err and err.count("\n") == 2  # after the note on q


def test_the_paper_model_still_needs_its_q(tmp_path, capsys):
    code, _, err = run(capsys, "draw", "--out", str(tmp_path / "arms.png"))
    assert code == 2 and "--q" in err and err.count("\n") == 1
