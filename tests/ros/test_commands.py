"""The wiring of ``nao-coop run``, ``set-scheme`` and ``watch`` (tools/commands.py): the parsed
options reach the tools as they say, the tools' answers become the exit code and one line, bad
input is one line and exit 2 before anything starts."""

from __future__ import annotations

import pytest

from nao_coop_dynamics.tools import launcher, set_scheme, watch
from nao_coop_dynamics.tools.commands import main


@pytest.fixture
def calls(monkeypatch):
    """What set-scheme, watch and run would have done; their answers set per test."""
    record: dict = {"answer": (0, "ok: active scheme no. 41 10100-10001 (sequence 1)", True), "watch": 0}

    def call(*args):
        record["call"] = args
        return record["answer"]

    def watching(*args):
        record["watched"] = args
        return record["watch"]

    monkeypatch.setattr(set_scheme, "call", call)
    monkeypatch.setattr(watch, "watch", watching)
    monkeypatch.setattr(launcher, "exec_node", lambda *args: record.setdefault("exec", args))
    return record


def test_set_scheme_passes_the_options_and_prints_the_answer(capsys, calls):
    assert main(["set-scheme", "41"]) == 0
    assert calls["call"] == ("41", "default", True, 5.0, 0.0, "scheme_manager/set_scheme")
    assert capsys.readouterr() == (calls["answer"][1] + "\n", "")
    argv = ["set-scheme", "10100-10001", "--strictness", "best-effort", "--at-rest", "--timeout", "2.5"]
    assert main([*argv, "--switch-timeout", "0", "--service", "/robot/scheme_manager/set_scheme"]) == 0
    assert calls["call"] == ("10100-10001", "best-effort", False, 2.5, 0.0, "/robot/scheme_manager/set_scheme")


def test_a_refusal_is_exit_1_on_stdout_and_no_answer_is_exit_1_on_stderr(capsys, calls):
    calls["answer"] = (1, "refused: active scheme no. 4 11100-00100 (sequence 0); did not apply", True)
    assert main(["set-scheme", "41"]) == 1
    assert capsys.readouterr() == (calls["answer"][1] + "\n", "")
    calls["answer"] = (1, "no service scheme_manager/set_scheme within 5 s (is the scheme_manager running?)", False)
    assert main(["set-scheme", "41"]) == 1
    assert capsys.readouterr() == ("", f"nao-coop: {calls['answer'][1]}\n")


def test_a_scheme_the_manager_would_refuse_to_parse_never_reaches_it(capsys, calls):
    assert main(["set-scheme", "RShoulderPitch,Nope,LElbowYaw,LWristYaw"]) == 2
    assert "call" not in calls and "unknown joint names" in capsys.readouterr().err


def test_watch_passes_its_options_plain_when_not_a_terminal_and_names_a_silent_suite(capsys, calls):
    assert main(["watch", "--duration", "3", "--refresh", "0.5"]) == 0
    assert calls["watched"] == (3.0, 0.5, True)  # pytest's stdout is no terminal
    assert main(["watch"]) == 0 and calls["watched"] == (None, 0.25, True)
    calls["watch"] = 1
    assert main(["watch", "--plain"]) == 1
    assert (
        capsys.readouterr().err == "nao-coop: nothing received from the suite (is it running, on this ROS_DOMAIN_ID?)\n"
    )


def test_run_hands_the_rest_of_the_line_to_the_node(calls):
    assert main(["run", "nao_coop_dynamics", "controller", "--ros-args", "-p", "kp:=100.0"]) == 0
    assert calls["exec"] == ("nao_coop_dynamics", "controller", ["--ros-args", "-p", "kp:=100.0"])


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["run", "nao_coop_dynamics", "no_such_node"], "it has: control_loop, controller"),
        (["run", "no_such_package", "x"], "not found in AMENT_PREFIX_PATH"),
        (["run", "nao_coop_dynamics"], "required"),
        (["set-scheme", "1111-00000"], "not 5+5 bits"),
        (["set-scheme", "41", "--strictness", "lenient"], "invalid choice"),
        (["set-scheme", "41", "--timeout", "-1"], "outside [0.001, 3600] (seconds)"),
        (["set-scheme", "41", "--switch-timeout", "nan"], "--switch-timeout"),
        (["watch", "--duration", "0"], "outside [0.001, 3600] (seconds)"),
        (["watch", "--refresh", "1e9"], "outside [0.001, 3600] (seconds)"),
    ],
)
def test_bad_input_is_one_line_exit_2(capsys, argv, fragment):
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == "" and fragment in err and len(err.strip().splitlines()) == 1


def test_set_scheme_with_robot_parses_the_described_robot_s_masks(capsys, calls):
    """``nao-coop --robot so101_pair set-scheme MASK``: the pair's masks and joint names reach the
    manager; a mask of Baxter's length or a Table 2 number is one line, exit 2, before any call."""
    from nao_coop_dynamics.cli.main import main as nao_coop

    assert nao_coop(["--robot", "so101_pair", "set-scheme", "01010-01010"]) == 0
    assert calls["call"][0] == "01010-01010"
    del calls["call"]
    for bad, fragment in (("0110100-1101011", "0110100-1101011"), ("41", "Table 2's numbers are NAO's")):
        assert nao_coop(["set-scheme", bad, "--robot", "so101_pair"]) == 2
        err = capsys.readouterr().err
        assert fragment in err and err.count("\n") == 1 and "call" not in calls, err
