"""Which motor losses a scheme set survives: the census per lost joint and per lost pair.

Given the admissible m-joint schemes (the census, :mod:`census`), losing joints L leaves

- the admissible schemes that actuate none of L (they run on as they are), and
- the redundant sets, k > m actuated joints, whose joints outside L still contain an
  admissible m-joint scheme: such a set redistributes its torque over the motors left,
  without a switch. A set is admissible exactly when it contains an admissible scheme
  (:mod:`actuation_census`), so this counts the sets admissible after the loss; a set that
  never actuated L counts as surviving, as a scheme does.

Pure and for any robot: n joints, m actuated in a scheme, given by the caller. Joint sets
are bit masks (joint j is bit j), so "contains an admissible scheme" is one table over the
2^n subsets, filled once.
"""

from __future__ import annotations

import itertools
import statistics
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

MAX_JOINTS = 20  # the subset tables have 2^n entries: some 25 MB at 20 joints (two 7-joint arms: 16 k)


class FaultCensusError(ValueError):
    """Inputs the census cannot count over: the message says what was wrong."""


@dataclass(frozen=True)
class LossSurvival:
    """What is left after losing some joints' motors."""

    lost: tuple[int, ...]  # the lost joints, 0-based, sorted
    admissible: int  # admissible m-joint schemes actuating none of them
    redundant_sets: int  # sets of more than m joints that stay admissible without them


@dataclass(frozen=True)
class FaultCensus:
    """The census of every single loss and every lost pair (``max_lost`` joints at most)."""

    n_joints: int
    m: int
    intact: LossSurvival  # nothing lost: the admissible schemes and sets of the census
    losses: tuple[LossSurvival, ...]  # every single joint, then every pair..., lexicographic

    def of_size(self, count: int) -> list[LossSurvival]:
        """The losses of ``count`` joints, in lexicographic order."""
        return [loss for loss in self.losses if len(loss.lost) == count]


def _mask(joints: Iterable[int]) -> int:
    return sum(1 << j for j in joints)


def contains_admissible_table(admissible_masks: Iterable[int], n_joints: int) -> np.ndarray:
    """Whether each subset of the n joints contains an admissible scheme.

    Args:
        admissible_masks: the admissible schemes as bit masks (joint j is bit j).
        n_joints: n.

    Returns:
        2^n flags, indexed by a subset's mask: the supersets of the given masks (a sum over
        subsets, one joint at a time: a subset with joint j contains a scheme when it does
        without j).
    """
    table = np.zeros(1 << n_joints, dtype=bool)
    table[list(admissible_masks)] = True
    for joint in range(n_joints):
        halves = table.reshape(-1, 2, 1 << joint)  # [:, 1] are the subsets with the joint
        halves[:, 1] |= halves[:, 0]
    return table


def _checked(admissible: Iterable[Sequence[int]], n_joints: int, m: int) -> list[tuple[int, ...]]:
    if not 1 <= n_joints <= MAX_JOINTS:
        raise FaultCensusError(f"the number of joints must be 1 to {MAX_JOINTS}, got {n_joints}")
    if not 1 <= m <= n_joints:
        raise FaultCensusError(f"a scheme actuates 1 to {n_joints} joints, got m = {m}")
    schemes = []
    for joints in admissible:
        joints = tuple(sorted(joints))
        if len(joints) != m or len(set(joints)) != m or any(not 0 <= j < n_joints for j in joints):
            raise FaultCensusError(f"a scheme actuates {m} distinct joints of 0-{n_joints - 1}, got {joints}")
        schemes.append(joints)
    return sorted(set(schemes))


def fault_census(admissible: Iterable[Sequence[int]], n_joints: int, m: int, max_lost: int = 2) -> FaultCensus:
    """The schemes and the redundant sets left after each loss of one to ``max_lost`` joints.

    Args:
        admissible: the admissible m-joint schemes, each as its 0-based actuated joints
            (``Scheme.joints`` of the census' admissible verdicts).
        n_joints: the robot's number of joints n.
        m: the number of actuated joints of a scheme (the closed chain's degrees of freedom).
        max_lost: the largest number of joints lost together (none of more joints than the robot has).

    Returns:
        The counts with nothing lost and after each loss; FaultCensusError (one line) when a
        scheme is not m distinct joints of the n.
    """
    schemes = _checked(admissible, n_joints, m)
    if max_lost < 0:
        raise FaultCensusError(f"the number of joints lost together cannot be negative, got {max_lost}")
    scheme_masks = [_mask(s) for s in schemes]
    table = contains_admissible_table(scheme_masks, n_joints)
    subsets = np.arange(1 << n_joints, dtype=np.int64)
    size = sum((subsets >> j) & 1 for j in range(n_joints))
    redundant = subsets[size > m]  # every set of more than m joints, by its mask
    full = (1 << n_joints) - 1

    def left(lost: tuple[int, ...]) -> LossSurvival:
        gone = _mask(lost)
        return LossSurvival(
            lost=lost,
            admissible=sum(not s & gone for s in scheme_masks),
            redundant_sets=int(np.count_nonzero(table[redundant & (full ^ gone)])),
        )

    losses = tuple(
        left(lost) for count in range(1, max_lost + 1) for lost in itertools.combinations(range(n_joints), count)
    )
    return FaultCensus(n_joints=n_joints, m=m, intact=left(()), losses=losses)


def fault_records(census: FaultCensus, joint_names: Sequence[str]) -> list[dict]:
    """One object per loss, as ``nao-coop schemes --faults --format json`` prints them.

    Args:
        census: from :func:`fault_census`.
        joint_names: the robot's joint names, in joint order.

    Returns:
        ``{"lost": [names], "admissible": schemes left, "redundant_sets": sets left}`` per loss,
        single joints first, then pairs, in lexicographic order (other tools rely on the first two keys).
    """
    _check_names(census, joint_names)
    return [
        {
            "lost": [joint_names[j] for j in loss.lost],
            "admissible": loss.admissible,
            "redundant_sets": loss.redundant_sets,
        }
        for loss in census.losses
    ]


def _check_names(census: FaultCensus, joint_names: Sequence[str]) -> None:
    if len(joint_names) != census.n_joints:
        raise FaultCensusError(f"{len(joint_names)} joint names for {census.n_joints} joints")


def _joint(joint_names: Sequence[str], j: int) -> str:
    return f"{j + 1} {joint_names[j]}"


def _spread(values: list[int]) -> str:
    return f"min {min(values)}, median {statistics.median(values):g}, max {max(values)}"


def format_faults(census: FaultCensus, joint_names: Sequence[str]) -> str:
    """The census as text (Markdown): each single loss in full, the pairs summarised.

    Args:
        census: from :func:`fault_census` (with pairs, ``max_lost`` >= 2, for the summary).
        joint_names: the robot's joint names, in joint order.

    Returns:
        The single losses' table, then the pairs' spread (min, median, max of each count)
        and the worst pairs (fewest schemes left), lines ending in a newline.
    """
    _check_names(census, joint_names)
    m, n, intact = census.m, census.n_joints, census.intact
    sizes = f"{m + 1} to {n} motors" if m + 1 < n else f"{n} motors"
    lines = [
        f"Nothing lost: {intact.admissible} admissible {m}-joint schemes, "
        f"{intact.redundant_sets} admissible redundant sets ({sizes}).",
        "",
        "| lost joint | schemes left | redundant sets left |",
        "|---|---|---|",
    ]
    for loss in census.of_size(1):
        lines.append(f"| {_joint(joint_names, loss.lost[0])} | {loss.admissible} | {loss.redundant_sets} |")
    pairs = census.of_size(2)
    if pairs:
        fewest = min(p.admissible for p in pairs)
        worst = [p for p in pairs if p.admissible == fewest]
        named = "; ".join(
            f"{' + '.join(_joint(joint_names, j) for j in p.lost)} ({p.redundant_sets} redundant sets left)"
            for p in worst
        )
        lines += [
            "",
            f"{len(pairs)} lost pairs: schemes left {_spread([p.admissible for p in pairs])}; "
            f"redundant sets left {_spread([p.redundant_sets for p in pairs])}.",
            f"Worst {'pair' if len(worst) == 1 else 'pairs'}, {fewest} schemes left: {named}.",
        ]
    return "\n".join(lines) + "\n"
