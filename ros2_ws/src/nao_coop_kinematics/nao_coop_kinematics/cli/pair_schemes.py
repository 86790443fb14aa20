"""``nao-coop schemes`` for a described robot (``--robot``, or a quick look): the census of its
C(N, m) schemes (analysis/pair_census.py), or with ``--actuated K`` of its sets of K > m motors.

The JSON output is a contract (docs/robots.md): a list with one object per actuated set, each
with at least ``actuated`` (joint names as in the URDF), ``admissible`` and, when inadmissible,
``reason``; with ``--distinct`` (arms that are each other's image: analysis/pair_mirror.py) one
per image pair, with its image's joints as ``mirror``. A set of K > m motors is admissible
exactly when it contains an admissible scheme (analysis/actuation_census.py); its
``minimal_admissible`` counts them.
"""

from __future__ import annotations

import csv
import io
import itertools
import json

from nao_coop_kinematics.analysis.fault_census import contains_admissible_table
from nao_coop_kinematics.analysis.pair_census import PairCensus, pair_census
from nao_coop_kinematics.analysis.pair_mirror import PairMirror, pair_mirror
from nao_coop_kinematics.cli.support import UsageError
from nao_coop_kinematics.model.arm_pair import ArmPair

NO_SCHEME = "contains no admissible scheme"


def scheme_records(pair: ArmPair, census: PairCensus, mirror: PairMirror | None = None) -> list[dict]:
    """One record per scheme, in the census's (lexicographic) order; with ``mirror``, one per
    image pair (the first of the two), naming its image's joints."""
    records, seen = [], set()
    for v in census.verdicts:
        if mirror is not None:
            image = mirror.scheme(v.actuated)
            if tuple(v.actuated) in seen:
                continue
            seen.update((tuple(v.actuated), image))
        record = {
            "actuated": [pair.joint_names[j] for j in v.actuated],
            "admissible": v.admissible,
            **({} if v.admissible else {"reason": v.reason}),
            "min_sigma": v.max_sigma,
        }
        if mirror is not None:
            record["mirror"] = [pair.joint_names[j] for j in image]
        records.append(record)
    return records


def actuated_records(pair: ArmPair, census: PairCensus, k: int) -> list[dict]:
    """One record per set of ``k`` motors (k > m): admissible when it contains an admissible scheme."""
    masks = [sum(1 << j for j in v.actuated) for v in census.admissible]
    contains = contains_admissible_table(masks, pair.n)
    records = []
    for joints in itertools.combinations(range(pair.n), k):
        mask = sum(1 << j for j in joints)
        minimal = sum(1 for a in masks if a & mask == a)
        record = {"actuated": [pair.joint_names[j] for j in joints], "admissible": bool(contains[mask])}
        if not record["admissible"]:
            record["reason"] = NO_SCHEME
        records.append({**record, "minimal_admissible": minimal})
    return records


def run_schemes(args, pair: ArmPair) -> int:
    """The command's output for ``pair`` (``args``: format, samples, seed, actuated, distinct, faults)."""
    if args.faults:
        raise UsageError("--faults runs on the paper's NAO model only so far")
    mirror = pair_mirror(pair) if args.distinct else None
    if args.distinct and mirror is None:
        raise UsageError(f"--distinct: {pair.name}'s arms are not each other's image: every scheme is distinct")
    census = pair_census(pair, args.samples, args.seed)
    m = census.mobility.m
    k = m if args.actuated is None else args.actuated
    if not m <= k <= pair.n:
        raise UsageError(f"--actuated {k}: {pair.name} has mobility {m} and {pair.n} joints: give {m} to {pair.n}")
    if mirror is not None and k != m:
        raise UsageError("--distinct lists schemes of m motors: leave out --actuated")
    records = scheme_records(pair, census, mirror) if k == m else actuated_records(pair, census, k)
    if args.format == "json":
        print(json.dumps(records, indent=1))
    elif args.format == "csv":
        out = io.StringIO()
        fields = list(dict.fromkeys(key for r in records for key in r))
        writer = csv.DictWriter(out, fieldnames=fields)
        writer.writeheader()
        for record in records:
            writer.writerow({**record, "actuated": " ".join(record["actuated"])})
        print(out.getvalue(), end="")
    else:
        print(format_table(pair, census, records, k, args.samples, args.seed), end="")
    return 0


def format_table(pair: ArmPair, census: PairCensus, records: list[dict], k: int, samples: int, seed: int) -> str:
    width = max(len(" ".join(r["actuated"])) for r in records)
    lines = [f"{'actuated':{width}s}  adm  reason"]
    for r in records:
        lines.append(
            f"{' '.join(r['actuated']):{width}s}  {'yes' if r['admissible'] else 'no ':3s}  {r.get('reason', '')}"
        )
    admissible = sum(r["admissible"] for r in records)
    mobility = census.mobility
    what = "schemes" if k == mobility.m else f"sets of {k} motors"
    lines.append(
        f"\n{pair.name}: {pair.n} joints ({pair.n_first} + {pair.n - pair.n_first}), mobility {mobility.m} "
        f"(J_c of rank {mobility.rank}); {len(records)} {what}: {admissible} admissible, "
        f"{len(records) - admissible} inadmissible; checked over {samples} random closed configurations (seed {seed})"
    )
    return "\n".join(lines) + "\n"
