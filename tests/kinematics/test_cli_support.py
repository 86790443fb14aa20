"""cli/support.py: global options before or after the command (a command's copy never overwrites
the global one, two different values are one line of bad input), and the message helpers."""

from __future__ import annotations

import argparse

import pytest

from nao_coop_kinematics.cli.support import (
    ArgumentParser,
    UsageError,
    add_configuration_options,
    description,
    naming,
    plural,
)


def toy_parser() -> ArgumentParser:
    """A global --config and --debug, a command with an option of its own, another without any."""
    parser = ArgumentParser(prog="toy")
    parser.add_global_argument("--config", help="a file")
    parser.add_global_argument("--debug", action="store_true", help="tracebacks")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=ArgumentParser)
    commands.add_parser("plain")
    commands.add_parser("own").add_argument("--format", default="table", help="the output")
    parser.add_global_argument("--late", default="x", help="added after the commands")
    return parser


# argv -> (config, debug, late) parsed
PLACES = [
    (["plain"], (None, False, "x")),
    (["--config", "a", "plain"], ("a", False, "x")),
    (["plain", "--config", "a"], ("a", False, "x")),
    (["--config", "a", "plain", "--config", "a"], ("a", False, "x")),  # the same twice: no conflict
    (["--debug", "own", "--format", "json"], (None, True, "x")),
    (["own", "--format", "json", "--debug"], (None, True, "x")),
    (["--debug", "own", "--debug"], (None, True, "x")),
    (["own", "--late", "y"], (None, False, "y")),
    (["--late", "y", "own", "--config", "b"], ("b", False, "y")),
]


@pytest.mark.parametrize(("argv", "expected"), PLACES)
def test_a_global_option_is_taken_before_or_after_the_command(argv, expected):
    args = toy_parser().parse_args(argv)
    assert (args.config, args.debug, args.late) == expected
    assert not [name for name in vars(args) if "after the command" in name]  # the copies leave nothing behind


@pytest.mark.parametrize(
    ("argv", "line"),
    [
        (["--config", "a", "plain", "--config", "b"], "--config given twice, a before the command and b after it"),
        (["--late", "y", "own", "--late", "z"], "--late given twice, y before the command and z after it"),
    ],
)
def test_two_different_values_are_a_conflict(argv, line):
    with pytest.raises(UsageError, match=line):
        toy_parser().parse_args(argv)


def test_a_parser_parses_twice_alike():
    parser = toy_parser()
    assert parser.parse_args(["plain", "--config", "a"]).config == "a"
    assert parser.parse_args(["--config", "b", "plain"]).config == "b"


def test_the_configuration_options_say_their_unit():
    parser = argparse.ArgumentParser()
    add_configuration_options(parser)
    helps = {a.dest: a.help for a in parser._actions if a.dest in ("q", "grasp")}
    assert all("rad" in text and "10 joint angles" in text for text in helps.values()), helps


def test_a_description_is_the_docstring_s_whole_first_paragraph():
    doc = """The ``nao-coop`` thing: one, two,
    three.

    Details."""
    assert description(doc) == "The nao-coop thing: one, two, three."


@pytest.mark.parametrize(
    ("subject", "error", "line"),
    [
        ("bags/nope", "bags/nope: not a bag (no such directory)", "bags/nope: not a bag (no such directory)"),
        ("bags/x", "no topic joint_states\n in it", "bags/x: no topic joint_states in it"),
        ("b", ValueError("b/b_0.mcap: cut"), "b/b_0.mcap: cut"),
    ],
)
def test_naming_names_the_subject_once(subject, error, line):
    assert naming(subject, error) == line


@pytest.mark.parametrize(("count", "text"), [(0, "0 workers"), (1, "1 worker"), (2, "2 workers")])
def test_plural(count, text):
    assert plural(count, "worker") == text
