"""Which robot a command analyses: ``--robot NAME|FILE`` (default ``nao_t14``, the paper's model),
or a quick look at any URDF without writing a description:

- ``--urdf FILE --base LINK --tips FIRST_TIP SECOND_TIP`` (both arms in one URDF);
- ``--arm-urdf FILE --tip LINK --bases "x y z roll pitch yaw" "x y z roll pitch yaw"`` (one arm
  used twice; the copies' names prefixed ``left_`` and ``right_``).

A quick look holds every other joint at 0, takes a 1 kg object of 0.1 m at the first tip and
picks its own initial configuration (arm_pair.pick_initial), and says so on stderr. A
described robot's configuration on the command line is N values in its joint order
(:func:`pair_configuration`).
"""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import pathlib
import shutil
import sys
import tempfile
from collections.abc import Iterator

import numpy as np
import yaml

from nao_coop_kinematics.cli.support import UsageError, joint_values
from nao_coop_kinematics.closure.pair_closure import closed_initial
from nao_coop_kinematics.model.arm_pair import ArmPair, build_arm_pair
from nao_coop_kinematics.model.config_io import ROBOT_FILE, config_dir, load_robot_config, read_yaml
from nao_coop_kinematics.model.robot_description import load_description, parse_description

PAPER_ROBOT = "nao_t14"  # the paper's MDH model (config/nao_t14.yaml), not a URDF description
CLOSED_RESIDUAL = 1e-6  # [m, rad] a closure residual above this: q does not close the described loop
QUICK_OBJECT = {"mass": 1.0, "com": [0.0, 0.0, 0.0], "inertia": [1 / 600, 0.0, 0.0, 1 / 600, 0.0, 1 / 600]}


def add_robot_options(parser) -> None:
    """The robot options, global (before the command or after it)."""
    parser.add_global_argument(
        "--robot",
        metavar="NAME|FILE",
        help=f"a robot description: a shipped one (config/robots/NAME.yaml) or a file (default: {PAPER_ROBOT})",
    )
    parser.add_global_argument("--urdf", metavar="FILE", help="quick look: one URDF holding both arms")
    parser.add_global_argument("--base", metavar="LINK", help="quick look with --urdf: the arms' base link")
    parser.add_global_argument(
        "--tips", nargs=2, metavar=("FIRST_TIP", "SECOND_TIP"), help="quick look with --urdf: the two tip links"
    )
    parser.add_global_argument("--arm-urdf", metavar="FILE", help="quick look: one arm's URDF, used twice")
    parser.add_global_argument("--tip", metavar="LINK", help="quick look with --arm-urdf: the arm's tip link")
    parser.add_global_argument(
        "--bases",
        nargs=2,
        metavar=("FIRST_POSE", "SECOND_POSE"),
        help='quick look with --arm-urdf: each copy\'s base pose, "x y z roll pitch yaw" (m, rad)',
    )


def nodes_robot(args, command: str) -> str:
    """The ``robot`` a command gives its nodes: "" for NAO, else the description ``--robot``
    names, a file made absolute (the nodes' working directory may differ).

    Raises:
        UsageError: a quick look (``--urdf``, ``--arm-urdf``): it has no file the nodes could read.
    """
    import pathlib

    if quick_look(args) is not None:
        raise UsageError(f"{command}: the nodes read a description: give --robot NAME|FILE, not a quick look")
    robot = getattr(args, "robot", None)
    if robot in (None, PAPER_ROBOT):
        return ""
    path = pathlib.Path(robot)
    return str(path.resolve()) if path.suffix in (".yaml", ".yml") and path.exists() else robot


def _pose(text: str, which: str) -> list[float]:
    try:
        values = [float(v) for v in text.split()]
    except ValueError:
        raise UsageError(f"--bases: the {which} pose {text!r} is not numbers") from None
    if len(values) != 6:
        raise UsageError(f"--bases: the {which} pose has {len(values)} numbers, not 6 (x y z roll pitch yaw)")
    return values


def quick_look(args) -> dict | None:
    """The description's mapping of a quick look, or None without one."""
    tree = [getattr(args, k, None) for k in ("urdf", "base", "tips")]
    copies = [getattr(args, k, None) for k in ("arm_urdf", "tip", "bases")]
    if not any(tree) and not any(copies):
        return None
    if any(tree) and any(copies):
        raise UsageError("--urdf/--base/--tips and --arm-urdf/--tip/--bases are two forms: give one")
    if getattr(args, "robot", None):
        raise UsageError("--robot and a quick look (--urdf or --arm-urdf) name two robots: give one")
    if any(tree):
        if not all(tree):
            raise UsageError("a quick look with --urdf needs --base LINK and --tips FIRST_TIP SECOND_TIP")
        urdf, base, tips = tree
        source = {"urdf": str(pathlib.Path(urdf).resolve()), "base": base, "tips": list(tips)}
    else:
        if not all(copies):
            raise UsageError("a quick look with --arm-urdf needs --tip LINK and --bases FIRST_POSE SECOND_POSE")
        urdf, tip, bases = copies
        poses = [_pose(bases[0], "first"), _pose(bases[1], "second")]
        source = {"arm_urdf": str(pathlib.Path(urdf).resolve()), "tip": tip, "bases": poses}
    name = pathlib.Path(urdf).stem.removesuffix(".urdf")
    return {"name": name, "source": source, "grasp": {"object": [0.0] * 6}, "object": QUICK_OBJECT}


def robot_pair(args) -> ArmPair | None:
    """The robot the command names, as an arm pair; None for the paper's model (``nao_t14``).

    Raises:
        ConfigError, UsageError: one line naming what is wrong.
    """
    data = quick_look(args)
    robot = getattr(args, "robot", None)
    described = data is not None or robot not in (None, PAPER_ROBOT)
    if described and (getattr(args, "config", None) or getattr(args, "inertia_source", None)):
        named = f"--robot {robot}" if data is None else "a quick look"
        raise UsageError(f"--config and --inertia-source are the paper model's; {named} is a description: give one")
    if data is not None:
        pair = closed_initial(build_arm_pair(parse_description(data, "the quick look")))
        picked = ", ".join(f"{n} {v:.3f}" for n, v in zip(pair.joint_names, pair.q_initial))
        print(f"nao-coop: quick look at {data['name']}: initial configuration picked: {picked} (rad)", file=sys.stderr)
        return pair
    if robot in (None, PAPER_ROBOT):
        return None
    return closed_initial(build_arm_pair(load_description(robot)))


def paper_only(args: argparse.Namespace, command: str) -> None:
    """Refuse another robot for a command that so far runs the paper's model only."""
    if quick_look(args) is not None or getattr(args, "robot", None) not in (None, PAPER_ROBOT):
        raise UsageError(
            f"{command} runs the paper's NAO model ({PAPER_ROBOT}) only so far; "
            "`nao-coop schemes` takes any robot (docs/robots.md)"
        )


@contextlib.contextmanager
def nodes_config(args: argparse.Namespace) -> Iterator[None]:
    """The robot of a command that starts nodes (demo, hold's suite...), reaching them.

    The nodes read their robot from ``$NAO_COOP_CONFIG/nao_t14.yaml``: a ``--config`` file or an
    ``--inertia-source`` given to the command is checked here (one line if wrong, before any
    node starts), then handed to the nodes through a copy of the config directory with that
    file in its place, for the command's duration.
    """
    config_file, inertia = getattr(args, "config", None), getattr(args, "inertia_source", None)
    if not config_file and not inertia:
        yield
        return
    load_robot_config(config_file, inertia_source=inertia)  # raises ConfigError: one line
    source = pathlib.Path(config_file) if config_file else config_dir() / ROBOT_FILE
    data = read_yaml(source)
    if inertia:
        data["inertia_source"] = inertia
    previous = os.environ.get("NAO_COOP_CONFIG")
    with tempfile.TemporaryDirectory(prefix="nao_coop_config_") as directory:
        shutil.copytree(config_dir(), directory, dirs_exist_ok=True)
        (pathlib.Path(directory) / ROBOT_FILE).write_text(yaml.safe_dump(data, sort_keys=False))
        os.environ["NAO_COOP_CONFIG"] = directory
        try:
            yield
        finally:
            if previous is None:
                os.environ.pop("NAO_COOP_CONFIG", None)
            else:
                os.environ["NAO_COOP_CONFIG"] = previous


def warn_outside_limits(pair: ArmPair, joints, values, what: str) -> None:
    """One warning line on stderr per joint of ``joints`` whose value is outside its limits."""
    for j, value in zip(joints, values):
        if not pair.lower[j] - 1e-9 <= value <= pair.upper[j] + 1e-9:
            print(
                f"nao-coop: warning: {what}: {pair.joint_names[j]} = {value:.3f} rad is outside its limits "
                f"[{pair.lower[j]:.3f}, {pair.upper[j]:.3f}]",
                file=sys.stderr,
            )


def pair_configuration(pair: ArmPair, values, what: str) -> np.ndarray | None:
    """N joint values from the command line (description order), warnings for the limits."""
    if values is None:
        return None
    q = joint_values(values, pair.n, what)
    if np.any(np.abs(q) > 100.0):
        raise UsageError(f"{what} values must be angles in rad (|q| <= 100), got {np.abs(q).max():g}")
    warn_outside_limits(pair, range(pair.n), q, what)
    return q


def finite_or_none(value: float) -> float | None:
    """A margin for JSON: None where it is not a number (a special configuration)."""
    return None if math.isnan(value) or math.isinf(value) else value
