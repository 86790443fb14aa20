"""The ``scene`` action of ``nao-coop bag``: ``nao-coop bag scene BAG --out NEW [--params-file FILE]``.

Wiring for the ``bag`` command (:func:`add_arguments` and :func:`run`); the work is
:func:`nao_coop_dynamics.bags.scene.add_scene`.
"""

from __future__ import annotations

import argparse

from nao_coop_kinematics.cli.support import UsageError
from nao_coop_kinematics.runtime.params_file import load_suite_object


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options ``bag scene`` needs beyond the bag (``--params-file`` is the bag command's)."""
    parser.add_argument("--out", help="scene: the new bag's directory")
    parser.add_argument("--rate", type=float, default=30.0, help="scene: markers per second of log time")


def run(args: argparse.Namespace) -> int:
    """Copy ``args.bag`` to ``args.out`` with the scene and robot_description added, and verify the copy."""
    from nao_coop_dynamics.bags.reader import BagFormatError, verify
    from nao_coop_dynamics.bags.scene import add_scene
    from nao_coop_dynamics.bags.writer import BagError

    if not getattr(args, "out", None):
        raise UsageError("bag scene needs --out NEW (the bag with the scene added)")
    rate = getattr(args, "rate", 30.0)
    if not 0 < rate <= 1000:
        raise UsageError(f"--rate must be in (0, 1000] Hz, got {rate:g}")
    suite = load_suite_object(args.params_file)
    try:
        added = add_scene(args.bag, args.out, suite, rate=rate)
        contents = verify(added.out)
    except (BagFormatError, BagError) as error:
        raise UsageError(str(error)) from None
    print(
        f"{added.out}: {added.copied} messages copied from {args.bag}, {added.scenes} scenes on "
        f"{added.scene_topic} and the URDF on {added.description_topic}; {contents.messages} messages read back"
    )
    return 0
