"""A fallback per actuated joint, precomputed: the scheme to switch to the cycle its motor is lost. Pure.

The scheme manager is too slow to choose after a fault (niced, batching every 20 ms), so the
choice is made ahead, for the scheme in force and the reference ahead, and the loop applies it
at once. For each actuated joint j the fallback is, in this order:

1. a redundant current set (k > 4 motors) whose k - 1 others are still admissible with the
   margin and within the peak torques: no switch, the torque redistributed among them
   ("redistribute");
2. otherwise the candidate without j (and without any joint already lost) of least predicted
   power loss, eta over the reference (:func:`switching.predicted_eta`, the automatic mode's
   prediction), with the margin and within the peak torques ("switch");
3. otherwise none: "fatal: hold what it can", with the least-eta regular candidate, margin and
   peaks aside, as ``best_effort`` (None when no candidate is even regular).

The margin of a candidate is the smallest of its singularity margin over the reference (sigma of
J_s,dep or of N_A, the manager's) and, for a 4-joint scheme, the actuation margin of
:func:`~nao_coop_kinematics.analysis.margins.singularity_margins` at the reference's first pose
(its wrench system as well as J_s,dep). A fallback never actuates the lost joint, so it is never
the scheme in force.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from nao_coop_dynamics.control.switching import is_admissible, predicted_eta
from nao_coop_dynamics.model.clidm import ClosedLoopDynamics
from nao_coop_dynamics.model.redundant import RedundantDynamics
from nao_coop_kinematics.actuation import ActuatedSet, motor_count
from nao_coop_kinematics.analysis.margins import singularity_margins
from nao_coop_kinematics.schemes import N_ACTUATED, Scheme

JointSet = Scheme | ActuatedSet
Reference = list[tuple[float, tuple[np.ndarray, np.ndarray, np.ndarray]]]  # [(t, (q, qd, qdd))]


class FallbackKind(StrEnum):
    REDISTRIBUTE = "redistribute"  # a redundant set keeps its other motors: no switch
    SWITCH = "switch"
    FATAL = "fatal"  # no admissible scheme avoids the joint with the margin: hold what it can


@dataclass(frozen=True)
class Prediction:
    """A candidate over the reference: predicted eta [N^2 m^2 s], its margin (unit-free) and its
    largest |tau| / peak."""

    eta: float
    margin: float
    torque_ratio: float

    @property
    def regular(self) -> bool:
        return bool(np.isfinite(self.eta))

    def feasible(self, margin: float) -> bool:
        """Regular, at least ``margin`` from a singularity, within the peak torques."""
        return self.regular and self.margin >= margin and self.torque_ratio <= 1.0


@dataclass(frozen=True)
class Fallback:
    """What to do when joint ``lost``'s motor is lost.

    kind: see :class:`FallbackKind`; scheme: the joints to actuate (None when fatal);
    prediction: the scheme's (None when fatal); best_effort: when fatal, the least-eta regular
    candidate without the joint (None if none); message: one line.
    """

    lost: int
    kind: FallbackKind
    scheme: JointSet | None
    prediction: Prediction | None
    best_effort: JointSet | None
    message: str


@dataclass(frozen=True)
class FallbackTable:
    """The fallbacks of the scheme in force, one per actuated joint."""

    current: JointSet
    entries: tuple[Fallback, ...]

    def for_joint(self, joint: int) -> Fallback | None:
        """The fallback when ``joint``'s motor is lost; None when ``joint`` is not actuated now."""
        return next((e for e in self.entries if e.lost == joint), None)

    @property
    def fatal(self) -> list[int]:
        """The joints whose loss no admissible scheme survives with the margin."""
        return [e.lost for e in self.entries if e.kind == FallbackKind.FATAL]


def predict(
    dynamics: ClosedLoopDynamics,
    scheme: JointSet,
    reference: Reference,
    peak: np.ndarray,
    redundant: RedundantDynamics | None = None,
) -> Prediction:
    """A candidate's predicted eta, margin and torque ratio over ``reference`` (see the module)."""
    eta, sigma, ratio = predicted_eta(dynamics, scheme, reference, redundant, peak)
    if isinstance(scheme, Scheme) and np.isfinite(eta):
        sigma = min(sigma, singularity_margins(dynamics.chain, reference[0][1][0], scheme)["actuation"])
    return Prediction(float(eta), float(sigma), float(ratio))


def remainder(current: JointSet, lost: int) -> JointSet | None:
    """A redundant set without ``lost`` (a Scheme when 4 joints are left); None from a 4-joint scheme."""
    if motor_count(current) <= N_ACTUATED:
        return None
    joints = tuple(j for j in current.joints if j != lost)
    return Scheme(joints) if len(joints) == N_ACTUATED else ActuatedSet(joints)


def choose(
    lost: int,
    current: JointSet,
    candidates: Sequence[JointSet],
    predictions: dict[JointSet, Prediction],
    margin: float,
    avoid: frozenset[int],
    name: str,
) -> Fallback:
    """The fallback of one joint from the candidates' predictions (the module's order)."""
    gone = avoid | {lost}
    rest = remainder(current, lost)
    if rest is not None and rest in predictions and not gone & set(rest.joints):
        prediction = predictions[rest]
        if prediction.feasible(margin):
            message = f"{name} lost: {rest} redistributes the torque without a switch (eta {prediction.eta:.3g})"
            return Fallback(lost, FallbackKind.REDISTRIBUTE, rest, prediction, None, message)
    without = [s for s in candidates if not gone & set(s.joints) and s in predictions]
    feasible = [s for s in without if predictions[s].feasible(margin)]
    if feasible:
        best = min(feasible, key=lambda s: (predictions[s].eta, s.joints))
        p = predictions[best]
        message = f"{name} lost: switch to {best} (eta {p.eta:.3g}, margin {p.margin:.3g})"
        return Fallback(lost, FallbackKind.SWITCH, best, p, None, message)
    regular = [s for s in without if predictions[s].regular]
    best_effort = min(regular, key=lambda s: (predictions[s].eta, s.joints)) if regular else None
    why = (
        f"none of the {len(without)} admissible schemes without it keeps the margin {margin:g} within the peak torques"
        if without
        else "no admissible scheme avoids it"
    )
    return Fallback(lost, FallbackKind.FATAL, None, None, best_effort, f"fatal: {name} lost, {why}: hold what it can")


def fallback_table(
    dynamics: ClosedLoopDynamics,
    current: JointSet,
    candidates: Iterable[JointSet],
    admissible: set[Scheme],
    reference: Reference,
    margin: float,
    peak: np.ndarray,
    redundant: RedundantDynamics | None = None,
    avoid: Iterable[int] = (),
    joint_names: Sequence[str] | None = None,
) -> FallbackTable:
    """The fallback of every actuated joint of ``current`` (see the module).

    Args:
        dynamics: the controller's CLIDM.
        current: the scheme (or redundant set) in force.
        candidates: the schemes a fault may switch to (the automatic mode's: the census'
            cooperative ones; redundant sets need ``redundant``).
        admissible: the census' admissible 4-joint schemes.
        reference: the reference ahead, [(t, (q, qd, qdd))], two samples at least (a hold: the
            pose twice, at rest).
        margin: the least singularity margin (the manager's ``singularity_margin``).
        peak: the motors' peak torques now (a weak motor's lower).
        redundant: the generalized CLIDM, for sets of more than 4 joints.
        avoid: joints already lost: no fallback actuates them.
        joint_names: names for the messages (default "joint j", 0-based).

    Returns:
        The table.
    """
    if len(reference) < 2:
        raise ValueError(f"a fallback table needs two reference samples at least, got {len(reference)}")
    avoid = frozenset(avoid)
    pool = [s for s in dict.fromkeys(candidates) if s != current and is_admissible(s, admissible)]
    rests = [r for j in current.joints if (r := remainder(current, j)) is not None and is_admissible(r, admissible)]
    # predicted once each: a candidate serves every joint it avoids; one that avoids none serves none
    predictions = {
        s: predict(dynamics, s, reference, peak, redundant)
        for s in dict.fromkeys([*rests, *pool])
        if not avoid & set(s.joints) and set(current.joints) - set(s.joints)
    }
    entries = tuple(
        choose(j, current, pool, predictions, margin, avoid, joint_names[j] if joint_names else f"joint {j}")
        for j in current.joints
    )
    return FallbackTable(current, entries)
