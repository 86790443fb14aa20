"""The ``nao-coop`` command line.

Exit codes: 0 success, 2 bad input (one line on stderr naming the problem).
"""
from __future__ import annotations

import argparse
import json
import sys

from .config_io import load_robot_config
from .model import build_model
from .robot_config import ConfigError
from .summary import format_summary, model_summary


class UsageError(Exception):
    """Bad input from the user: reported in one line, exit code 2."""


def _cmd_summary(args: argparse.Namespace) -> int:
    config = load_robot_config(args.config, inertia_source=args.inertia_source)
    summary = model_summary(config, build_model(config))
    print(json.dumps(summary, indent=2) if args.format == "json" else format_summary(summary))
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="nao-coop", description=__doc__.splitlines()[0])
    parser.add_argument("--config", help="robot YAML (default: config/nao_t14.yaml)")
    parser.add_argument("--inertia-source", choices=["nao_urdf", "paper_literal"],
                        help="override the config's inertia_source")
    commands = parser.add_subparsers(dest="command", required=True)
    summary = commands.add_parser("summary", help="print the model: joints, limits, masses")
    summary.add_argument("--format", choices=["table", "json"], default="table")
    summary.set_defaults(run=_cmd_summary)
    return parser




def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except (ConfigError, UsageError) as error:
        print(f"nao-coop: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
