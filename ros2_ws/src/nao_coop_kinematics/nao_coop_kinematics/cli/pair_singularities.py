"""``nao-coop singularities --robot R``: a described robot's serial singularities and each
admissible scheme's parallel ones, found over random configurations
(analysis/pair_singularities.py); Table 3 stays the paper model's."""

from __future__ import annotations

import json

from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.analysis.pair_singularities import NEAR, pair_singularities
from nao_coop_kinematics.model.arm_pair import ArmPair

DEFAULT_SAMPLES = 100


def singularity_records(pair: ArmPair, samples: int, seed: int, threshold: float) -> dict:
    """The JSON record: the serial figures, then one row per admissible scheme, worst first."""
    found = pair_singularities(pair, pair_census(pair), samples, seed, threshold)
    rows = [
        {
            "actuated": [pair.joint_names[j] for j in actuated],
            "parallel_share": near.share,
            "parallel_worst_sigma": near.worst_sigma,
            "parallel_worst_q": near.worst_q.tolist(),
        }
        for actuated, near in sorted(found.parallel.items(), key=lambda item: -item[1].share)
    ]
    return {
        "robot": pair.name,
        "joints": list(pair.joint_names),
        "samples": found.samples,
        "seed": seed,
        "threshold": threshold,
        "serial_share": found.serial.share,
        "serial_worst_sigma": found.serial.worst_sigma,
        "serial_worst_q": found.serial.worst_q.tolist(),
        "schemes": rows,
    }


def run_singularities(args, pair: ArmPair) -> int:
    samples = DEFAULT_SAMPLES if args.samples is None else args.samples
    seed = 1 if args.seed is None else args.seed
    threshold = NEAR if args.threshold is None else args.threshold
    record = singularity_records(pair, samples, seed, threshold)
    if args.format == "json":
        print(json.dumps(record, indent=1))
        return 0
    rows = record["schemes"]
    width = max(len(" ".join(r["actuated"])) for r in rows) if rows else 8
    print(f"{pair.name}: {record['samples']} random configurations (seed {seed}), near = a margin below {threshold:g}")
    print(
        f"serial (the closed chain's, every scheme's): near in {100 * record['serial_share']:.1f} % of them, "
        f"smallest margin {record['serial_worst_sigma']:.3g}"
    )
    print(f"\n{'actuated':{width}s}  near parallel  smallest margin")
    for r in rows:
        share, worst = 100 * r["parallel_share"], r["parallel_worst_sigma"]
        print(f"{' '.join(r['actuated']):{width}s}  {share:11.1f} %  {worst:15.3g}")
    return 0
