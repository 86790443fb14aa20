"""The census of each shipped robot description, as the table of docs/robots.md.

python tools/robot_census_table.py          # rewrite the table between its markers
python tools/robot_census_table.py --check  # exit 1 if it is stale (what the tests check)
"""

from __future__ import annotations

import argparse
import collections
import pathlib
import sys

from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.model.arm_pair import build_arm_pair
from nao_coop_kinematics.model.robot_description import load_description
from nao_coop_kinematics.runtime.parameter_docs import replace_between

REPO = pathlib.Path(__file__).resolve().parents[1]
DOCS = REPO / "docs" / "robots.md"
BEGIN, END = "<!-- robot census: tools/robot_census_table.py -->", "<!-- /robot census -->"
SAMPLES, SEED = 40, 0  # the command's defaults would be 100; 40 as the reference census


def census_table(config: pathlib.Path) -> str:
    """One row per shipped description: N, m, the schemes, the admissible ones, the others by reason."""
    rows = [
        "| robot | N | m | schemes | admissible | inadmissible, by reason |",
        "|---|---|---|---|---|---|",
    ]
    for path in sorted((config / "robots").glob("*.yaml")):
        pair = build_arm_pair(load_description(path.stem, config))
        census = pair_census(pair, SAMPLES, SEED)
        reasons = collections.Counter(v.reason for v in census.verdicts if not v.admissible)
        others = "; ".join(f"{n}: {reason}" for reason, n in sorted(reasons.items())) or "none"
        n_second = pair.n - pair.n_first
        rows.append(
            f"| `{pair.name}` | {pair.n} ({pair.n_first} + {n_second}) | {census.mobility.m} | "
            f"{len(census.verdicts)} | {len(census.admissible)} | {others} |"
        )
    return "\n".join(rows)


def replaced(text: str, table: str) -> str:
    try:
        return replace_between(text, BEGIN, END, table)
    except ValueError as error:
        raise SystemExit(f"{DOCS}: {error}") from None


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only say whether docs/robots.md is current")
    args = parser.parse_args(argv)
    text = DOCS.read_text()
    new = replaced(text, census_table(REPO / "config"))
    if args.check:
        if new != text:
            print(f"{DOCS}: the census table is stale: run python tools/robot_census_table.py", file=sys.stderr)
            return 1
        return 0
    DOCS.write_text(new)
    print(f"{DOCS}: census table {'rewritten' if new != text else 'already current'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
