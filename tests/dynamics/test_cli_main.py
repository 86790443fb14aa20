"""The ``nao-coop`` command line as a whole (cli/main.py): its help text is complete, and the
global options work before the command and after it."""

from __future__ import annotations

import argparse
import json

import pytest
from cli_runner import runner

from nao_coop_dynamics.cli import main as cli
from nao_coop_kinematics.cli.support import description
from nao_coop_kinematics.model.config_io import config_dir

ROBOT = str(config_dir() / "nao_t14.yaml")


def commands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    (action,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return dict(action.choices)


def every_action():
    parser = cli.build_parser()
    parser.parse_args(["summary"])  # the commands get their copies of the global options at a parse
    for name, command in commands(parser).items():
        for action in command._actions:
            if not isinstance(action, argparse._HelpAction):
                yield name, action


def test_every_option_of_every_command_has_a_help_string():
    missing = [f"{name} {'/'.join(a.option_strings) or a.dest}" for name, a in every_action() if not a.help]
    assert not missing, f"no help: {', '.join(missing)}"


def test_the_angles_say_their_unit():
    angles = [a.help for name, a in every_action() if a.dest in ("q", "grasp", "actuated") and name != "schemes"]
    assert angles and all("rad" in text for text in angles if "motors" not in text), angles


def test_the_description_is_whole():
    text = cli.build_parser().description
    assert text == description(cli.__doc__) and text.endswith(".")
    assert "analysis at a configuration" in text and "``" not in text


run = runner(cli.main)


@pytest.mark.parametrize(
    "argv",
    [
        ["--config", ROBOT, "summary", "--format", "json"],
        ["summary", "--format", "json", "--config", ROBOT],
        ["summary", "--config", ROBOT, "--inertia-source", "paper_literal", "--format", "json"],
        ["--inertia-source", "paper_literal", "summary", "--format", "json", "--config", ROBOT],
    ],
)
def test_the_global_options_are_taken_before_and_after_the_command(capsys, argv):
    code, out, err = run(capsys, *argv)
    assert code == 0 and err == ""
    summary = json.loads(out)
    assert ("paper_literal" in out) == ("paper_literal" in argv), summary.get("inertia_source")


def test_a_global_option_given_twice_with_two_values_is_bad_input(capsys):
    code, out, err = run(capsys, "--inertia-source", "nao_urdf", "summary", "--inertia-source", "paper_literal")
    assert code == 2 and out == ""
    assert err.strip() == (
        "nao-coop: --inertia-source given twice, nao_urdf before the command and paper_literal after it: give it once"
    )


def test_a_bad_global_option_after_the_command_names_it(capsys):
    code, _, err = run(capsys, "summary", "--config", "no/such.yaml")
    assert code == 2 and "no/such.yaml: no such file (robot YAML)" in err and len(err.strip().splitlines()) == 1


def test_hold_prints_each_schemes_hold_and_the_rotations_schedule(capsys):
    code, out, err = run(capsys, "hold", "--duration", "300", "--format", "json")
    assert code == 0 and err == ""
    record = json.loads(out)
    assert record["horizon_s"] == 300.0 and record["configuration"]["object_mass"] == 0.2
    assert "assumed" in record["thermal"]["provenance"] and len(record["thermal"]["motors"]) == 5
    assert record["rotation"]["start"] == "11100-00100"  # config/suite.yaml's initial_scheme, no. 4
    assert not record["rotation"]["reached_limit"] and record["rotation"]["held_s"] == 300.0
    code, out, err = run(capsys, "hold", "--duration", "300", "--start", "auto", "--mass", "0.5")
    assert code == 0 and err == "" and "rotation from " in out and "first limit" in out.splitlines()[0]


def test_hold_refuses_bad_input_in_one_line(capsys, tmp_path):
    thermal = tmp_path / "thermal.yaml"
    text = (config_dir() / "thermal" / "nao_t14.yaml").read_text()
    thermal.write_text(text.replace("r_th: 38.0, time_constant: 300.0", "r_th: -38.0, time_constant: 300.0", 1))
    for argv, fragment in [
        (["--thermal", str(thermal)], "motors[0].r_th: must be positive"),
        (["--start", "14"], "--start: scheme 11000-00011 cannot hold the object here"),
        (["--duration", "nan"], "--duration"),
        (["--mass", "-1"], "--mass"),
    ]:
        code, out, err = run(capsys, "hold", *argv)
        assert code == 2 and out == "" and fragment in err and len(err.strip().splitlines()) == 1, err
