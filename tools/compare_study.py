#!/usr/bin/env python3
"""Compare two runs of ``nao-coop study`` row by row (power_loss.csv): the same statuses
and eta, by the criteria of issue 11.

- regular rows (the path's smallest sigma >= --sigma, in the baseline): the same status
  and flags, and eta within --rtol relative;
- near-singular rows (sigma below --sigma: rounding grows as 1/sigma) and rows whose status
  or flags differ (a fold flips the branch) are counted and listed; together they must
  stay under --max-share of the rows.

Usage: tools/compare_study.py BASELINE_DIR_OR_CSV NEW_DIR_OR_CSV [--rtol 1e-9] [--sigma 1e-3]
Exit status 0 when the criteria hold, 1 when not, 2 on bad input.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import pathlib
import sys

KEY = ("trajectory", "mask", "run_mask")
FLAGS = ("status", "near_singular", "out_of_range", "peak_exceeded", "nominal_exceeded", "speed_exceeded")


def read_rows(path: pathlib.Path) -> dict[tuple, dict]:
    file = path / "power_loss.csv" if path.is_dir() else path
    try:
        with open(file, newline="") as stream:
            rows = list(csv.DictReader(stream))
    except OSError as error:
        raise SystemExit(f"compare_study: cannot read {file}: {error.strerror or error}") from None
    if not rows or any(k not in rows[0] for k in KEY + ("eta", "min_sigma")):
        raise SystemExit(f"compare_study: {file} is not a study's power_loss.csv")
    return {tuple(r[k] for k in KEY): r for r in rows}


def number(text: str) -> float:
    return float(text) if text not in ("", "None") else math.nan


def compare(baseline: dict[tuple, dict], new: dict[tuple, dict], rtol: float, sigma: float) -> dict:
    missing = sorted(set(baseline) ^ set(new))
    regular_bad, near_singular, flipped = [], [], []
    worst = 0.0
    for key in sorted(set(baseline) & set(new), key=lambda k: (int(k[0]), k[1], k[2])):
        a, b = baseline[key], new[key]
        eta_a, eta_b = number(a["eta"]), number(b["eta"])
        low = not number(a["min_sigma"]) >= sigma  # NaN (a failed path) is not regular either
        same_flags = all(a[f] == b[f] for f in FLAGS)
        if math.isnan(eta_a) or math.isnan(eta_b) or math.isinf(eta_a) or math.isinf(eta_b):
            same_eta = (eta_a == eta_b) or (math.isnan(eta_a) and math.isnan(eta_b))
            error = 0.0 if same_eta else math.inf
        else:
            error = abs(eta_b - eta_a) / max(abs(eta_a), 1e-300)
            same_eta = error <= rtol
        entry = {
            "trajectory": int(key[0]),
            "mask": key[1],
            "run_mask": key[2],
            "status": (a["status"], b["status"]),
            "differing": [f for f in FLAGS if a[f] != b[f]],
            "min_sigma": number(a["min_sigma"]),
            "eta": (eta_a, eta_b),
            "relative_error": error,
        }
        if not same_flags:
            flipped.append(entry)
        elif low:
            if not same_eta:
                near_singular.append(entry)
        elif not same_eta:
            regular_bad.append(entry)
        else:
            worst = max(worst, error)
    rows = len(baseline)
    share = (len(near_singular) + len(flipped)) / max(1, rows)
    return {
        "rows": rows,
        "missing_or_extra": [list(k) for k in missing],
        "regular_beyond_rtol": regular_bad,
        "near_singular_differing": near_singular,
        "status_or_flags_differing": flipped,
        "largest_regular_relative_error": worst,
        "share_listed": share,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("baseline", type=pathlib.Path)
    parser.add_argument("new", type=pathlib.Path)
    parser.add_argument("--rtol", type=float, default=1e-9)
    parser.add_argument("--sigma", type=float, default=1e-3)
    parser.add_argument("--max-share", type=float, default=0.002)
    parser.add_argument("--json", type=pathlib.Path, help="write the full comparison here")
    args = parser.parse_args(argv)
    try:
        result = compare(read_rows(args.baseline), read_rows(args.new), args.rtol, args.sigma)
    except SystemExit as error:
        print(error, file=sys.stderr)
        return 2
    ok = (
        not result["missing_or_extra"] and not result["regular_beyond_rtol"] and result["share_listed"] < args.max_share
    )
    print(
        f"rows: {result['rows']}; missing or extra: {len(result['missing_or_extra'])}; "
        f"regular rows beyond {args.rtol:g}: {len(result['regular_beyond_rtol'])}; "
        f"largest regular relative error of eta: {result['largest_regular_relative_error']:.2e}"
    )
    print(
        f"near-singular rows (sigma < {args.sigma:g}) differing beyond {args.rtol:g}: "
        f"{len(result['near_singular_differing'])}; rows with another status or flags: "
        f"{len(result['status_or_flags_differing'])}; together {100 * result['share_listed']:.3f} % "
        f"(limit {100 * args.max_share:.3f} %)"
    )
    listed = result["regular_beyond_rtol"] + result["near_singular_differing"] + result["status_or_flags_differing"]
    for entry in listed:
        print(
            f"  trajectory {entry['trajectory']} {entry['run_mask']}: status {entry['status'][0]} -> "
            f"{entry['status'][1]}, sigma {entry['min_sigma']:.2e}, eta {entry['eta'][0]:.9g} -> "
            f"{entry['eta'][1]:.9g} (relative {entry['relative_error']:.1e})"
            + (f"; differs: {', '.join(entry['differing'])}" if entry["differing"] else "")
        )
    if args.json:
        args.json.write_text(json.dumps(result, indent=1, default=str))
    print("same answers: " + ("yes" if ok else "NO"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
