"""What every ``nao-coop`` command shares: one error path, checked option types, the model
and the scheme from the command line. Public: the dynamics commands use it too.

Exit codes: 0 success; 1 a failure of the environment (a file that cannot be written, a
missing dependency, an internal error); 2 bad input (one line on stderr naming the
argument or file and what was wrong); 141 a closed pipe (``nao-coop ... | head``), quiet.
``--debug`` shows the traceback instead.
"""

from __future__ import annotations

import argparse
import math
import os
import pathlib
import re
import sys
from collections.abc import Callable, Sequence

import numpy as np

from nao_coop_kinematics.closure.closure import ClosedChain
from nao_coop_kinematics.model.config_io import load_robot_config, load_table2
from nao_coop_kinematics.model.model import build_model, with_grasp
from nao_coop_kinematics.model.robot_config import N_JOINTS, ConfigError, RobotConfig
from nao_coop_kinematics.schemes import Scheme, SchemeError, SchemeTable

CLOSED_TOL = 1e-9
EXIT_BAD_INPUT, EXIT_FAILURE, EXIT_BROKEN_PIPE = 2, 1, 141


class UsageError(Exception):
    """Bad input from the user: reported in one line, exit code 2."""


# what argparse takes for a negative number, not an option: it knows only -1 and -.5, so that
# ``--q -1e-3 ...`` or ``--seed -inf`` would be "unrecognized arguments" instead of a value
NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE)


class ArgumentParser(argparse.ArgumentParser):
    """argparse with its errors as :class:`UsageError` (one line, exit 2, no usage dump),
    negative numbers in any notation taken as values, and global options (``--config``...)
    taken before the command or after it."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER  # argparse's own hook for this (3.11-3.13)
        self.global_options: list[tuple[tuple[str, ...], dict, argparse.Action]] = []
        self.commands: argparse.Action | None = None

    def error(self, message: str):
        raise UsageError(message)

    def add_subparsers(self, **kwargs):
        self.commands = super().add_subparsers(**kwargs)
        return self.commands

    def add_global_argument(self, *flags: str, **kwargs) -> argparse.Action:
        """An option of the whole command line, accepted before the command and after it.

        Args:
            flags, kwargs: as for ``add_argument``.

        Returns:
            The top-level action; each command gets a copy (default SUPPRESS, its own dest)
            when the line is parsed, so that a command's copy never overwrites the global one.
        """
        action = self.add_argument(*flags, **kwargs)
        self.global_options.append((flags, kwargs, action))
        return action

    def parse_known_args(self, args=None, namespace=None):
        self._share_global_options()
        parsed, rest = super().parse_known_args(args, namespace)
        for flags, _, action in self.global_options:
            after = _after_command(action)
            if not hasattr(parsed, after):
                continue
            value, before = getattr(parsed, after), getattr(parsed, action.dest)
            delattr(parsed, after)
            if before != action.default and before != value:
                raise UsageError(
                    f"{flags[0]} given twice, {before} before the command and {value} after it: give it once"
                )
            setattr(parsed, action.dest, value)
        return parsed, rest

    def _share_global_options(self) -> None:
        """Each global option on every command that does not have it yet (commands are added
        after the global options, by several modules)."""
        if self.commands is None or not self.global_options:
            return
        for command in self.commands.choices.values():
            for flags, kwargs, action in self.global_options:
                copy = dict(kwargs, dest=_after_command(action), default=argparse.SUPPRESS)
                if kwargs.get("action") is None and "choices" not in kwargs:
                    copy.setdefault("metavar", action.dest.upper())
                try:
                    command.add_argument(*flags, **copy)
                except argparse.ArgumentError:  # added by an earlier parse, or the command's own option
                    pass


def _after_command(action: argparse.Action) -> str:
    """The dest of a global option's copy on a command."""
    return f"{action.dest} (after the command)"


def number(
    low: float = -math.inf, high: float = math.inf, integer: bool = False, what: str = "a number"
) -> Callable[[str], float]:
    """An argparse ``type``: a finite number within [low, high] (the documented cap).

    Args:
        low, high: the accepted range, inclusive.
        integer: whole numbers only.
        what: how the error names the value.

    Returns:
        The converter, raising argparse.ArgumentTypeError with the reason.
    """

    def convert(text: str) -> float:
        try:
            value = int(text) if integer else float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {'a whole number' if integer else 'a number'}") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{text!r} is not finite")
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"{value:g} is outside [{_show(low)}, {_show(high)}] ({what})")
        return value

    convert.__name__ = "integer" if integer else "number"  # argparse names the type in its message
    return convert


def text_file(what: str) -> Callable[[str], str]:
    """An argparse ``type``: a readable UTF-8 text file (a config or parameters YAML).

    Args:
        what: how the error names the file ("robot YAML").

    Returns:
        The converter, returning the path unchanged or raising argparse.ArgumentTypeError.
    """

    def convert(text: str) -> str:
        path = pathlib.Path(text)
        if not path.exists():
            raise argparse.ArgumentTypeError(f"{text}: no such file ({what})")
        if not path.is_file():
            raise argparse.ArgumentTypeError(f"{text}: not a file ({what})")
        try:
            path.read_bytes().decode("utf-8")
        except OSError as error:
            raise argparse.ArgumentTypeError(f"{text}: cannot read: {error.strerror or error}") from None
        except UnicodeDecodeError:
            raise argparse.ArgumentTypeError(f"{text}: not a text file ({what})") from None
        return text

    convert.__name__ = "file"
    return convert


def one_line(text: object) -> str:
    """A message on one line (YAML and LAPACK errors span several)."""
    return " ".join(str(text).split())


def naming(subject: object, error: object) -> str:
    """An error's message on one line, prefixed with ``subject`` (a path) unless it names it already.

    Args:
        subject: what the message is about, e.g. the bag's directory.
        error: the exception or message.

    Returns:
        ``"subject: message"``, or the message alone when it contains ``subject``.
    """
    message = one_line(error)
    return message if str(subject) in message else f"{subject}: {message}"


def plural(count: int, noun: str) -> str:
    """``count`` and ``noun``, with an s unless it is one: "1 worker", "2 workers"."""
    return f"{count} {noun}{'' if count == 1 else 's'}"


def _show(bound: float) -> str:
    return str(int(bound)) if math.isfinite(bound) and bound == int(bound) else f"{bound:g}"


def load(args) -> tuple[RobotConfig, object, SchemeTable]:
    """(config, model, Table 2) from the common options ``--config`` and ``--inertia-source``."""
    config = load_robot_config(args.config, inertia_source=args.inertia_source)
    return config, build_model(config), SchemeTable(load_table2())


def joint_values(values: Sequence[str], count: int, what: str) -> np.ndarray:
    """``count`` finite numbers from the command line, or UsageError naming ``what``."""
    if len(values) != count:
        raise UsageError(f"{what} needs {count} joint values, got {len(values)}")
    try:
        q = np.array([float(v) for v in values])
    except ValueError:
        raise UsageError(f"{what} values must be numbers, got {' '.join(values)}") from None
    if not np.all(np.isfinite(q)):
        raise UsageError(f"{what} values must be finite")
    return q


def parse_angles(values: Sequence[str] | None, what: str, config: RobotConfig, convention: str) -> np.ndarray | None:
    """Ten joint values from the command line, in MDH angles (``convention`` "mdh" or "nao")."""
    if values is None:
        return None
    q = joint_values(values, N_JOINTS, what)
    if np.any(np.abs(q) > 100.0):
        raise UsageError(f"{what} values must be angles in rad (|q| <= 100), got {np.abs(q).max():g}")
    return config.from_nao(q) if convention == "nao" else q


def range_warnings(config: RobotConfig, q: np.ndarray, what: str) -> list[str]:
    """One line per joint of ``q`` (MDH) outside NAO's range, naming the joint, value and range (NAO angles)."""
    q_nao = config.to_nao(q)
    low, high = config.to_nao(config.lower_mdh), config.to_nao(config.upper_mdh)
    low, high = np.minimum(low, high), np.maximum(low, high)
    return [
        f"warning: {what}: {config.joint_names[j]} = {q_nao[j]:.3f} rad is outside NAO's range "
        f"[{low[j]:.3f}, {high[j]:.3f}]"
        for j in range(N_JOINTS)
        if not low[j] - 1e-9 <= q_nao[j] <= high[j] + 1e-9
    ]


def warn_ranges(config: RobotConfig, q: np.ndarray | None, what: str) -> None:
    """Print :func:`range_warnings` on stderr."""
    if q is not None:
        for line in range_warnings(config, q, what):
            print(f"nao-coop: {line}", file=sys.stderr)


def parse_scheme(text: str, table: SchemeTable, config: RobotConfig) -> Scheme:
    """A scheme from a mask, a Table 2 number or joint names."""
    try:
        return table.parse(text, config.joint_names)
    except SchemeError as error:
        raise UsageError(str(error)) from None


def closed_chain(model, q: np.ndarray, grasp: np.ndarray | None) -> ClosedChain:
    """The closed chain of the grasp (default: ``q`` itself), checked to be closed at ``q``."""
    chain = ClosedChain(with_grasp(model, q if grasp is None else grasp, None))
    residual = chain.residual(q)
    if residual > CLOSED_TOL:
        raise UsageError(f"q does not close the loop for the given grasp (residual {residual:.3e})")
    return chain


def add_common_options(parser: ArgumentParser) -> None:
    """The options every ``nao-coop`` command takes, before the command or after it."""
    parser.add_global_argument(
        "--config", type=text_file("robot YAML"), help="robot YAML (default: config/nao_t14.yaml)"
    )
    parser.add_global_argument(
        "--inertia-source", choices=["nao_urdf", "paper_literal"], help="override the config's inertia_source"
    )
    parser.add_global_argument("--debug", action="store_true", help="show the traceback of a failure")


def add_configuration_options(parser: argparse.ArgumentParser, any_robot: bool = False) -> None:
    """``--q``, ``--grasp`` and ``--angles``: a configuration of the arms, read by :func:`parse_angles`.

    Args:
        any_robot: the command takes a described robot too: ``--q`` is then optional (its
            initial configuration), and the paper model's path checks it with :func:`required_q`.
    """
    parser.add_argument(
        "--q",
        nargs="+",
        required=not any_robot,
        metavar="Q",
        help=f"the {N_JOINTS} joint angles, rad (MDH angles, theta_j of Table 1, unless --angles nao)"
        + (
            "; a described robot's N values in its joint order, its initial configuration by default"
            if any_robot
            else ""
        ),
    )
    parser.add_argument(
        "--grasp",
        nargs="+",
        metavar="G",
        help=f"the {N_JOINTS} joint angles (rad) of the grasp that defines the object (default: q itself)",
    )
    parser.add_argument(
        "--angles", choices=["mdh", "nao"], default="mdh", help="MDH angles of Table 1 (default) or NAO's joint angles"
    )


def required_q(args: argparse.Namespace) -> None:
    """The paper model's ``--q`` is required (a described robot has an initial configuration)."""
    if getattr(args, "q", None) is None:
        raise UsageError(f"--q: the {N_JOINTS} joint angles are required for the paper's NAO model")


def description(docstring: str) -> str:
    """A command line's description from its module docstring: the first paragraph, on one
    line, without reST markup."""
    return one_line(docstring.strip().split("\n\n")[0].replace("``", ""))


def _quiet_stdout() -> None:
    """After a closed pipe: send what is left in stdout's buffer to /dev/null, so that the
    interpreter's last flush does not report the pipe again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (AttributeError, OSError, ValueError):  # stdout is not a file (tests, an embedding)
        pass


def run(parser: argparse.ArgumentParser, argv: list[str] | None = None) -> int:
    """Parse and run a command with the one error path of the module docstring."""
    argv = sys.argv[1:] if argv is None else list(argv)
    debug = "--debug" in argv
    try:
        args = parser.parse_args(argv)
        if not getattr(args, "any_robot", False):  # the commands that take any robot say so (set_defaults)
            from nao_coop_kinematics.cli.robot_options import paper_only

            paper_only(args, f"nao-coop {args.command}" if getattr(args, "command", None) else "nao-coop")
        code = args.run(args)
        sys.stdout.flush()  # a closed pipe shows here, not at interpreter exit
        return code
    except BrokenPipeError:
        # the reader left (``| head``): the Unix way is to stop quietly
        _quiet_stdout()
        return EXIT_BROKEN_PIPE
    except KeyboardInterrupt:
        return 130
    except (ConfigError, UsageError, SchemeError) as error:
        if debug:
            raise
        _report(one_line(error))
        return EXIT_BAD_INPUT
    except SystemExit as exit_:  # argparse's --help, or a command's own exit
        return exit_.code if isinstance(exit_.code, int) else 0
    except OSError as error:
        if debug:
            raise
        where = f" {error.filename}" if error.filename else ""
        _report(f"cannot access{where}: {one_line(error.strerror or error)}")
        try:  # stdout itself may be what failed (> /dev/full): its unwritten rest must not fail the exit too
            sys.stdout.flush()
        except (OSError, ValueError):
            _quiet_stdout()
        return EXIT_FAILURE
    except Exception as error:  # a failure of ours: one line, the traceback on --debug
        if debug:
            raise
        text = str(error).splitlines()[0] if str(error) else ""
        _report(f"internal error: {type(error).__name__}: {text} (run with --debug for the traceback)")
        return EXIT_FAILURE


def _report(line: str) -> None:
    try:
        print(f"nao-coop: {line}", file=sys.stderr)
        sys.stderr.flush()
    except (BrokenPipeError, OSError, ValueError):  # stderr closed too: nothing left to tell
        pass
