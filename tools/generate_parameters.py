"""Regenerate what the nodes' parameter schemas (``nodes/*.yaml``) give the docs and a full ROS install.

python tools/generate_parameters.py            # rewrite the tables of docs/nodes.md
python tools/generate_parameters.py --check    # exit 1 if they are stale (what the tests check)
python tools/generate_parameters.py --gpl DIR  # DIR/<node>.yaml for generate_parameter_library:
                                               # includes expanded, robot quantities resolved
"""

from __future__ import annotations

import argparse
import pathlib
import sys

import yaml

from nao_coop_dynamics.cli.suite_params import suite_schemas, suite_tables
from nao_coop_kinematics.model.config_io import load_robot_config
from nao_coop_kinematics.runtime.parameter_docs import replace_tables

DOCS = pathlib.Path(__file__).resolve().parents[1] / "docs" / "nodes.md"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only say whether docs/nodes.md is current")
    parser.add_argument("--gpl", metavar="DIR", help="write generate_parameter_library YAMLs to DIR")
    args = parser.parse_args(argv)
    config = load_robot_config()
    if args.gpl:
        out = pathlib.Path(args.gpl)
        out.mkdir(parents=True, exist_ok=True)
        for node, schema in suite_schemas(config).items():
            (out / f"{node}.yaml").write_text(yaml.safe_dump(schema.generate_parameter_library(), sort_keys=False))
        print(f"wrote {len(suite_schemas(config))} schemas to {out}")
        return 0
    text = DOCS.read_text()
    new = replace_tables(text, suite_tables(config))
    if args.check:
        if new != text:
            print(f"{DOCS}: parameter tables stale: run python tools/generate_parameters.py", file=sys.stderr)
            return 1
        return 0
    DOCS.write_text(new)
    print(f"{DOCS}: parameter tables {'rewritten' if new != text else 'already current'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
