"""The paper's findings about its actuation-scheme study, checked against ours.

Each claim of Section 8.2-9 (numbers in ``config/paper_study.yaml``) is put beside the same
quantity computed from a study's results (the rows of ``bands.csv`` and
``torque_violations.csv``, the mirror pairs of ``summary.json``), with a verdict:
``reproduced``, ``partly``, ``differs``, ``opposite`` or ``not run``. Pure: dicts in,
:class:`Finding` out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from nao_coop_kinematics.schemes import parse_mask

VERDICTS = ("reproduced", "partly", "differs", "opposite", "not run")
# a share of trajectories is "reproduced" within this ratio of the paper's, "partly" within the second
CLOSE_RATIO = (1.25, 2.0)


@dataclass(frozen=True)
class Finding:
    """One claim of the paper beside our figure for it."""

    claim: str  # what the paper says, in words
    paper: str  # the paper's numbers
    ours: str  # the same quantity from our results
    verdict: str  # one of VERDICTS


def _row(rows: list[dict], number: int) -> dict | None:
    """The row of a Table 2 number: the printed mask if it ran, else its mirror."""
    matches = [r for r in rows if int(r["paper_number"]) == number]
    if not matches:
        return None
    return next((r for r in matches if r["mask"] == r["run_mask"]), matches[0])


def _actuates(row: dict, joints: list[int]) -> bool:
    """Whether the run mask actuates all of ``joints`` (1-based)."""
    return all(j in parse_mask(row["run_mask"]).joint_numbers for j in joints)


def _finite_median(values: list[float]) -> float:
    finite = [v for v in values if math.isfinite(v)]
    return float(np.median(finite)) if finite else math.nan


def _counts(row: dict, labels: list[str]) -> str:
    return "/".join(str(int(row[label])) for label in labels)


def _not_run(claim: str, paper: str, what: str) -> Finding:
    return Finding(claim, paper, f"{what} not in this study", "not run")


def scheme_1_bands(bands: list[dict], labels: list[str], trajectories: int, paper: dict) -> Finding:
    """Scheme 1's counts per band: same most frequent band (the shape) or not."""
    spec = paper["scheme_1"]
    claim = f"scheme {spec['number']}: how often eta falls in each band"
    paper_text = f"{'/'.join(map(str, spec['bands']))} of {paper['trajectories']}"
    row = _row(bands, spec["number"])
    if row is None:
        return _not_run(claim, paper_text, f"no. {spec['number']}")
    ours = [int(row[label]) for label in labels]
    mode_paper, mode_ours = int(np.argmax(spec["bands"])), int(np.argmax(ours))
    verdict = "reproduced" if mode_ours == mode_paper else "partly" if abs(mode_ours - mode_paper) == 1 else "differs"
    return Finding(
        claim,
        paper_text + f" (most often {labels[mode_paper]})",
        f"{'/'.join(map(str, ours))} of {trajectories}, {int(row['failed'])} failed (most often {labels[mode_ours]})",
        verdict,
    )


def scheme_1_peak(violations: list[dict], paper: dict) -> Finding:
    """Scheme 1's share of trajectories above the peak torque against the paper's (CLOSE_RATIO)."""
    spec = paper["scheme_1"]
    claim = f"scheme {spec['number']}: trajectories that need more than the peak torque"
    share_paper = spec["above_peak"] / paper["trajectories"]
    paper_text = f"{spec['above_peak']} of {paper['trajectories']} ({share_paper:.0%})"
    row = _row(violations, spec["number"])
    if row is None or int(row["evaluated"]) == 0:
        return _not_run(claim, paper_text, f"no. {spec['number']}")
    share = int(row["peak"]) / int(row["evaluated"])
    ratio = share / share_paper
    close, near = CLOSE_RATIO
    verdict = "reproduced" if 1 / close <= ratio <= close else "partly" if 1 / near <= ratio <= near else "differs"
    return Finding(claim, paper_text, f"{int(row['peak'])} of {int(row['evaluated'])} evaluated ({share:.0%})", verdict)


def base_joints(bands: list[dict], labels: list[str], paper: dict) -> Finding:
    """Schemes with both base joints against the others: median eta and trajectories below 2."""
    joints = paper["base_joints"]
    claim = f"the best schemes actuate joints {' and '.join(map(str, joints))}"
    paper_text = "e.g. " + " and ".join(f"no. {n}" for n in paper["base_examples"])
    good = [r for r in bands if _actuates(r, joints)]
    rest = [r for r in bands if not _actuates(r, joints)]
    if not good or not rest:
        return _not_run(claim, paper_text, "both groups")
    low = labels[:2]  # the two lowest bands: eta below the second edge

    def summary(rows):
        return (
            _finite_median([float(r["median_eta"]) for r in rows]),
            float(np.mean([sum(int(r[label]) for label in low) for r in rows])),
        )

    (eta_good, low_good), (eta_rest, low_rest) = summary(good), summary(rest)
    wins = (eta_good < eta_rest) + (low_good > low_rest)
    verdict = "reproduced" if wins == 2 else "partly" if wins == 1 else "opposite"
    return Finding(
        claim,
        paper_text,
        f"{len(good)} schemes with both: median of their median eta {eta_good:.3g}, on average "
        f"{low_good:.1f} trajectories in {' or '.join(low)}; the other {len(rest)}: "
        f"{eta_rest:.3g} and {low_rest:.1f}",
        verdict,
    )


def pair_60_61(bands: list[dict], labels: list[str], trajectories: int, paper: dict) -> Finding:
    """Does the 'good' scheme of the pair have fewer trajectories above 100 and more in the
    lowest band than the 'bad' one, as the paper says?"""
    spec = paper["pair_60_61"]
    good_n, bad_n = spec["good"], spec["bad"]
    claim = f"no. {good_n} is good and no. {bad_n} bad: one actuator changed"
    paper_text = (
        f"{labels[-1]}: {spec['above_100'][0]} vs {spec['above_100'][1]}; {labels[0]}: "
        f"{spec['below_first_band'][0]} vs {spec['below_first_band'][1]} (of {paper['trajectories']})"
    )
    good, bad = _row(bands, good_n), _row(bands, bad_n)
    if good is None or bad is None:
        return _not_run(claim, paper_text, f"no. {good_n} or {bad_n}")
    high = (int(good[labels[-1]]), int(bad[labels[-1]]))
    low = (int(good[labels[0]]), int(bad[labels[0]]))
    agree = (high[0] < high[1]) + (low[0] > low[1])
    against = (high[0] > high[1]) + (low[0] < low[1])
    verdict = "reproduced" if agree == 2 else "opposite" if against == 2 else "partly"
    return Finding(
        claim,
        paper_text,
        f"{labels[-1]}: {high[0]} vs {high[1]}; {labels[0]}: {low[0]} vs {low[1]} (of {trajectories}); "
        f"failed {int(good['failed'])} vs {int(bad['failed'])}",
        verdict,
    )


def pair_11_12(bands: list[dict], labels: list[str], paper: dict) -> Finding:
    """A large disparity between two schemes: the ratio of their median eta."""
    spec = paper["pair_11_12"]
    a_n, b_n = spec["schemes"]
    claim = f"no. {a_n} and no. {b_n} differ as much (one actuator changed)"
    paper_text = f"a large disparity (read as a ratio of median eta of at least {spec['large_ratio']:g})"
    a, b = _row(bands, a_n), _row(bands, b_n)
    if a is None or b is None:
        return _not_run(claim, paper_text, f"no. {a_n} or {b_n}")
    eta_a, eta_b = float(a["median_eta"]), float(b["median_eta"])
    ratio = max(eta_a, eta_b) / min(eta_a, eta_b) if min(eta_a, eta_b) > 0 else math.inf
    better = a_n if eta_a < eta_b else b_n
    verdict = "reproduced" if ratio >= spec["large_ratio"] else "differs"
    return Finding(
        claim,
        paper_text,
        f"median eta {eta_a:.3g} vs {eta_b:.3g} (ratio {ratio:.2g}, no. {better} better); "
        f"bands {_counts(a, labels)} vs {_counts(b, labels)}",
        verdict,
    )


def avoid_joints(violations: list[dict], paper: dict) -> Finding:
    """Share of evaluated trajectories over the peak torque, with and without the joints."""
    joints = paper["avoid_joints"]
    claim = f"schemes that actuate joint {' or '.join(map(str, joints))} exceed the peak torque more often"
    paper_text = "Fig. 15: they should be avoided"

    def uses(row):
        return any(j in parse_mask(row["run_mask"]).joint_numbers for j in joints)

    def share(rows):
        evaluated = sum(int(r["evaluated"]) for r in rows)
        return sum(int(r["peak"]) for r in rows) / evaluated if evaluated else math.nan

    with_, without = [r for r in violations if uses(r)], [r for r in violations if not uses(r)]
    if not with_ or not without:
        return _not_run(claim, paper_text, "both groups")
    s_with, s_without = share(with_), share(without)
    verdict = "reproduced" if s_with > s_without else "opposite"
    return Finding(
        claim,
        paper_text,
        f"over the peak in {s_with:.0%} of the evaluated trajectories with them ({len(with_)} schemes), "
        f"{s_without:.0%} without ({len(without)} schemes)",
        verdict,
    )


def recommended(bands: list[dict], violations: list[dict], paper: dict) -> Finding:
    """The paper's recommended scheme: its rank by median eta and its peak-torque share."""
    spec = paper["recommended"]
    number = spec["number"]
    claim = f"no. {number} is a good choice: good power loss, few peak-torque violations"
    paper_text = (
        f"recommended (Section 9); read as: within the best {spec['good_share']:.0%} by median eta, "
        "and at most the median scheme's share of peak-torque violations"
    )
    band, violation = _row(bands, number), _row(violations, number)
    if band is None or violation is None or int(violation["evaluated"]) == 0:
        return _not_run(claim, paper_text, f"no. {number}")
    etas = sorted(float(r["median_eta"]) for r in bands if math.isfinite(float(r["median_eta"])))
    eta = float(band["median_eta"])
    rank = 1 + sum(e < eta for e in etas) if math.isfinite(eta) else len(bands)
    share = int(violation["peak"]) / int(violation["evaluated"])
    others = [v for v in violations if v is not violation and int(v["evaluated"])]
    typical = float(np.median([int(v["peak"]) / int(v["evaluated"]) for v in others])) if others else math.nan
    good_eta = rank <= max(1, round(spec["good_share"] * len(bands)))
    low_peak = share <= typical
    verdict = "reproduced" if good_eta and low_peak else "partly" if good_eta or low_peak else "differs"
    return Finding(
        claim,
        paper_text,
        f"median eta {eta:.3g}, {rank} of {len(bands)}; over the peak in {share:.0%} (median scheme: {typical:.0%})",
        verdict,
    )


def mirrors(mirror_pairs: list[dict], paper: dict) -> Finding:
    """Mirror pairs whose eta distributions differ (the study's KS test, Bonferroni)."""
    claim = "a scheme and its mirror perform the same over many trajectories"
    paper_text = "stated, used to run the mirror of the schemes with joint 10"
    if not paper.get("mirrors_same") or not mirror_pairs:
        return Finding(claim, paper_text, "needs a study run with --schemes all", "not run")
    differ = [p for p in mirror_pairs if p.get("differs")]
    ratios = [float(p["median_ratio"]) for p in mirror_pairs if p.get("median_ratio") is not None]
    spread = f"; median per-trajectory eta ratio {min(ratios):.2g}-{max(ratios):.2g}" if ratios else ""
    return Finding(
        claim,
        paper_text,
        f"{len(differ)} of {len(mirror_pairs)} pairs differ at 1 % (KS test){spread}",
        "reproduced" if not differ else "partly" if len(differ) < len(mirror_pairs) / 2 else "differs",
    )


def findings(
    bands: list[dict],
    violations: list[dict],
    mirror_pairs: list[dict],
    labels: list[str],
    trajectories: int,
    paper: dict,
) -> list[Finding]:
    """Every finding of the paper beside ours.

    Args:
        bands: the rows of ``bands.csv`` (counts per band label, ``failed``, ``median_eta``).
        violations: the rows of ``torque_violations.csv`` (``evaluated``, ``peak``, ...).
        mirror_pairs: ``summary.json``'s ``mirror_pairs`` (empty unless ``--schemes all``).
        labels: the band labels, lowest first (``study.band_labels``).
        trajectories: the study's number of trajectories.
        paper: ``config/paper_study.yaml``.

    Returns:
        The findings, in the paper's order.
    """
    return [
        scheme_1_bands(bands, labels, trajectories, paper),
        scheme_1_peak(violations, paper),
        pair_60_61(bands, labels, trajectories, paper),
        pair_11_12(bands, labels, paper),
        base_joints(bands, labels, paper),
        avoid_joints(violations, paper),
        recommended(bands, violations, paper),
        mirrors(mirror_pairs, paper),
    ]
