"""A lost or weak motor found from the closed chain's model, not from one joint. Pure (no ROS).

In a closed chain one joint does not "stop following" when its motor fails: the other motors
and the loop move it. What changes is the balance of the chain's dynamics on its admissible
motions. With N (n x m, orthonormal) spanning them (J_s N = 0, :func:`actuation.motion_basis`)
and N_A its rows of the actuated joints, the motors' torques tau_A satisfy
N_A^T tau_A = N^T (Gamma_tree(q, qd, qdd) - tau_f) (:mod:`~nao_coop_dynamics.model.redundant`).
The constrained residual

    r = N^T (Gamma_tree - tau_f) - N_A^T tau_A,cmd        (m values, N m)

is zero when the motors apply what was commanded. When motor j applies tau_j - e_j instead,
r = -N_A^T e_j e_j: along the column c_j = N_A^T e_j (row j of N). The joint is isolated by
how much of r, over the cycles of an alarm, lies along each column. N orthonormal keeps r
finite near a singularity of the scheme (no W = J_dep^-1 J_act); what degrades there is
the isolation: two columns nearly parallel give the same residual, so the verdict is
"ambiguous" with both candidates, never a guess.

The accelerations are not measured: each cycle's qdd is the backward difference of the measured
rates over the last cycle, (qd_k - qd_k-1) / dt, at the mid-point state, against the torque
commanded over that cycle (the previous cycle's command, held by the plant): one cycle of delay,
no filter beyond it. The alarm needs ``count`` abnormal cycles among the last ``window``, so
that one noisy cycle does not trip it.

Works for any n joints and m degrees of freedom: the sizes come from the model.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import pinocchio as pin

from nao_coop_dynamics.model.clidm import PassiveFriction
from nao_coop_kinematics.actuation import motion_basis
from nao_coop_kinematics.closure.closure import ClosedChain

# an isolated motor missing at least this fraction of its torque is cut (FAILED), less is weak
CUT_FRACTION = 0.9
# a column shorter than this (unit-free, rows of an orthonormal N): the motor barely moves the chain
TINY_COLUMN = 1e-9


class Verdict(StrEnum):
    """What the detector says after a cycle."""

    OK = "ok"  # no alarm (fewer than ``count`` abnormal cycles in the window)
    ISOLATED = "isolated"  # an alarm, explained by one motor: ``joint``
    AMBIGUOUS = "ambiguous"  # an alarm that several motors explain as well: ``candidates``
    UNEXPLAINED = "unexplained"  # an alarm no single motor explains (a model error, a push, two faults)


@dataclass(frozen=True)
class DetectorSettings:
    """Thresholds of the detector.

    Args:
        threshold: |r| above which a cycle is abnormal [N m].
        window: the last cycles looked at (n of "k of n").
        count: abnormal cycles among them that raise the alarm (k).
        explained: the least fraction of the residual's energy one motor must explain to be isolated.
        isolation_margin: a joint whose explained fraction is within this of the best is a candidate too.
        parallel_cos: columns of N_A^T more parallel than this (|cosine|) cannot be told apart.
        period: the control period [s]; a cycle whose interval is off it by more than ``jitter``
            (a state missed on a starved machine) is not judged and clears the window: the
            residual assumes one command held over one period. None judges every cycle.
        jitter: the relative tolerance on ``period``.
    """

    threshold: float = 0.05
    window: int = 5
    count: int = 3
    explained: float = 0.9
    isolation_margin: float = 0.05
    parallel_cos: float = 0.98
    period: float | None = None
    jitter: float = 0.25

    def __post_init__(self) -> None:
        if not self.threshold > 0:
            raise ValueError(f"threshold must be positive, got {self.threshold}")
        if not 1 <= self.count <= self.window:
            raise ValueError(f"count must be in [1, window ({self.window})], got {self.count}")
        if not 0 < self.explained <= 1 or not 0 <= self.isolation_margin < 1 or not 0 < self.parallel_cos <= 1:
            raise ValueError("explained in (0, 1], isolation_margin in [0, 1), parallel_cos in (0, 1]")


@dataclass(frozen=True)
class Residual:
    """One cycle's constrained residual.

    r: N^T (Gamma - tau_f) - N_A^T tau_A (m,); columns: N_A^T, one column per actuated joint
    (m, k); actuated: those joints (k).
    """

    r: np.ndarray
    columns: np.ndarray
    actuated: tuple[int, ...]

    @property
    def norm(self) -> float:
        return float(np.linalg.norm(self.r))


@dataclass(frozen=True)
class Sample:
    """A measured cycle: the time [s], q, qd, the torque commanded for the next cycle, the actuated joints."""

    t: float
    q: np.ndarray
    qd: np.ndarray
    tau_cmd: np.ndarray
    actuated: tuple[int, ...]


@dataclass(frozen=True)
class AbnormalCycle:
    """A cycle whose residual was over the threshold, and the torque it was formed against."""

    residual: Residual
    tau: np.ndarray


@dataclass(frozen=True)
class DetectorState:
    """What the detector carries from cycle to cycle: the last sample and the window's residuals
    (the abnormal ones; None for a normal cycle)."""

    last: Sample | None = None
    window: tuple[AbnormalCycle | None, ...] = ()


@dataclass(frozen=True)
class Detection:
    """The detector's answer after a cycle.

    verdict: see :class:`Verdict`; joint: the isolated joint (0-based), else None; candidates:
    the joints that explain the alarm, best first (one when isolated; when unexplained, the best
    two, which do not); explained: the fraction of the alarm's residual energy each candidate
    explains; missing: the torque the isolated motor failed to apply, over the commanded one
    (1: none applied, a cut motor; between 0 and 1: a weak one), NaN otherwise; residual: |r| of
    the cycle [N m] (NaN on the first cycle); abnormal: abnormal cycles in the window; message:
    one line on an alarm (joints 0-based), empty otherwise.
    """

    verdict: Verdict
    joint: int | None = None
    candidates: tuple[int, ...] = ()
    explained: tuple[float, ...] = ()
    missing: float = float("nan")
    residual: float = float("nan")
    abnormal: int = 0
    message: str = ""

    @property
    def alarm(self) -> bool:
        return self.verdict != Verdict.OK


def constrained_residual(
    basis: np.ndarray, generalized: np.ndarray, tau_cmd: np.ndarray, actuated: Sequence[int]
) -> Residual:
    """r = N^T (Gamma - tau_f) - N_A^T tau_A.

    Args:
        basis: N (n x m), orthonormal, J_s N = 0.
        generalized: Gamma_tree - tau_f (n,), the tree's torques less the passive joints' friction.
        tau_cmd: the commanded torques (n,; only the actuated ones are read).
        actuated: the actuated joints (0-based).

    Returns:
        The residual and the columns N_A^T it is isolated by.
    """
    act = list(actuated)
    columns = basis[act].T
    r = basis.T @ generalized - columns @ np.asarray(tau_cmd, float)[act]
    return Residual(r=r, columns=columns, actuated=tuple(act))


def isolate(residuals: Sequence[Residual], settings: DetectorSettings) -> tuple[Verdict, list[int], list[float]]:
    """The motor that explains abnormal residuals best, if one does alone.

    Args:
        residuals: the abnormal cycles' residuals.
        settings: ``explained``, ``isolation_margin`` and ``parallel_cos``.

    Returns:
        (verdict, candidates best first, their explained fractions).
    """
    energy = sum(float(res.r @ res.r) for res in residuals)
    along: dict[int, float] = {}
    for res in residuals:
        for column, joint in zip(res.columns.T, res.actuated):
            length = float(np.linalg.norm(column))
            share = float(column @ res.r) ** 2 / length**2 if length > TINY_COLUMN else 0.0
            along[joint] = along.get(joint, 0.0) + share
    fractions = {joint: value / energy for joint, value in along.items()} if energy > 0 else {}
    order = sorted(fractions, key=lambda j: (-fractions[j], j))
    if not order or fractions[order[0]] < settings.explained:
        return Verdict.UNEXPLAINED, order[:2], [fractions[j] for j in order[:2]]
    best = order[0]
    latest = residuals[-1]
    cosines = dict(zip(latest.actuated, parallel_cosines(latest.columns, latest.actuated, best)))
    candidates = [
        j
        for j in order
        if j == best
        or fractions[j] >= fractions[best] - settings.isolation_margin
        or cosines.get(j, 0.0) >= settings.parallel_cos
    ]
    verdict = Verdict.ISOLATED if len(candidates) == 1 else Verdict.AMBIGUOUS
    return verdict, candidates, [fractions[j] for j in candidates]


def parallel_cosines(columns: np.ndarray, actuated: Sequence[int], joint: int) -> np.ndarray:
    """|cos| of the angle between ``joint``'s column of N_A^T and each column (1 for itself)."""
    lengths = np.linalg.norm(columns, axis=0)
    own = columns[:, list(actuated).index(joint)]
    with np.errstate(invalid="ignore", divide="ignore"):
        cos = np.abs(columns.T @ own) / (lengths * np.linalg.norm(own))
    return np.nan_to_num(cos, nan=0.0)


def missing_fraction(residuals: Sequence[Residual], samples_tau: Sequence[float], joint: int) -> float:
    """The torque motor ``joint`` did not apply over the torque commanded to it (least squares over
    the cycles): r = -c_j (tau_cmd,j - tau_applied,j), so the fraction is -(c_j . r) / (|c_j|^2 tau_cmd,j)."""
    num, den = 0.0, 0.0
    for res, tau in zip(residuals, samples_tau):
        if joint not in res.actuated:
            continue
        column = res.columns[:, res.actuated.index(joint)]
        predicted = -column * tau  # the residual of a motor that applied nothing
        num += float(predicted @ res.r)
        den += float(predicted @ predicted)
    return num / den if den > 0 else float("nan")


class FaultDetector:
    """The constrained-residual detector of a closed chain's model (the controller's).

    Args:
        model: the grasped Pinocchio model the controller uses.
        friction: the passive joints' friction the controller models.
        settings: thresholds and persistence.
    """

    def __init__(
        self, model: pin.Model, friction: PassiveFriction | None = None, settings: DetectorSettings | None = None
    ):
        self.model = model
        self.data = model.createData()
        self.chain = ClosedChain(model)
        self.friction = friction or PassiveFriction()
        self.settings = settings or DetectorSettings()

    def residual(
        self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, tau_cmd: np.ndarray, actuated: Sequence[int]
    ) -> Residual:
        """The constrained residual at a state with known accelerations (measured or estimated).

        Args:
            q, qd, qdd: the joints' positions, rates and accelerations (n each).
            tau_cmd: the torques commanded (n; the actuated ones are read).
            actuated: the joints with a live motor.
        """
        gamma = pin.rnea(self.model, self.data, q, qd, qdd).copy()
        if self.friction.active:
            passive = [j for j in range(len(q)) if j not in set(actuated)]
            gamma[passive] -= self.friction.torque(np.asarray(qd)[passive])
        basis = motion_basis(self.chain.constraint_jacobian(q))
        return constrained_residual(basis, gamma, tau_cmd, actuated)

    def update(
        self,
        state: DetectorState,
        t: float,
        q: np.ndarray,
        qd: np.ndarray,
        tau_cmd: np.ndarray,
        actuated: Sequence[int],
    ) -> tuple[DetectorState, Detection]:
        """One control cycle: the measured state at ``t`` and the torque commanded from it.

        The residual of the cycle just ended is formed from the last sample and this one (the
        accelerations by backward difference, the torque commanded at the last sample).

        Args:
            state: the detector's state after the previous cycle (``DetectorState()`` at start).
            t: the measured state's time [s].
            q, qd: the measured positions and rates.
            tau_cmd: the torque commanded for the cycle that starts now (the controller's, clamped).
            actuated: the joints with a live motor under that command (the scheme's).

        Returns:
            The new state and the detection.
        """
        sample = Sample(float(t), np.array(q, float), np.array(qd, float), np.array(tau_cmd, float), tuple(actuated))
        last = state.last
        if last is None or not sample.t > last.t:  # the first cycle, or time went back (a restart)
            return DetectorState(last=sample), Detection(Verdict.OK)
        dt = sample.t - last.t
        if (
            self.settings.period is not None
            and abs(dt - self.settings.period) > self.settings.jitter * self.settings.period
        ):
            return DetectorState(last=sample), Detection(Verdict.OK)  # not one command over one period
        qdd = (sample.qd - last.qd) / dt
        res = self.residual((sample.q + last.q) / 2, (sample.qd + last.qd) / 2, qdd, last.tau_cmd, last.actuated)
        window, detection = assess(state.window, res, last.tau_cmd, self.settings)
        return DetectorState(last=sample, window=window), detection


def assess(
    window: tuple[AbnormalCycle | None, ...], res: Residual, tau_cmd: np.ndarray, settings: DetectorSettings
) -> tuple[tuple[AbnormalCycle | None, ...], Detection]:
    """One cycle's residual into the window, and the verdict on the window ("k of n", then isolation).

    Args:
        window: the last cycles (None: a normal one), oldest first.
        res: this cycle's residual.
        tau_cmd: the torque it was formed against.
        settings: thresholds and persistence.

    Returns:
        The window with this cycle (at most ``settings.window`` long) and the detection.
    """
    s = settings
    entry = AbnormalCycle(res, np.asarray(tau_cmd, float)) if res.norm > s.threshold else None
    window = (*window, entry)[-s.window :]
    abnormal = [e for e in window if e is not None]
    if len(abnormal) < s.count:
        return window, Detection(Verdict.OK, residual=res.norm, abnormal=len(abnormal))
    residuals = [e.residual for e in abnormal]
    verdict, candidates, fractions = isolate(residuals, s)
    joint = candidates[0] if verdict == Verdict.ISOLATED else None
    missing = (
        missing_fraction(residuals, [float(e.tau[joint]) for e in abnormal], joint)
        if joint is not None
        else float("nan")
    )
    if joint is not None and not math.isfinite(missing):
        # the motor was commanded no torque in those cycles: it cannot be the one that failed to
        # apply it (reported weak, its peak estimated from nothing would have been 0, and the
        # loop answered a fault that is not there: seen under a flood of bad messages)
        verdict, joint = Verdict.UNEXPLAINED, None
    message = alarm_message(verdict, candidates, fractions, missing, len(abnormal), s)
    return window, Detection(
        verdict, joint, tuple(candidates), tuple(fractions), missing, res.norm, len(abnormal), message
    )


def alarm_message(
    verdict: Verdict,
    candidates: Sequence[int],
    fractions: Sequence[float],
    missing: float,
    abnormal: int,
    settings: DetectorSettings,
) -> str:
    """One line on an alarm (joints 0-based; the caller names them)."""
    over = f"{abnormal} of the last {settings.window} cycles over {settings.threshold:g} N m"
    shares = ", ".join(f"joint {j} {100 * f:.0f} %" for j, f in zip(candidates, fractions))
    if verdict == Verdict.ISOLATED:
        kind = "cut" if missing >= CUT_FRACTION else "weak"
        return f"motor fault: joint {candidates[0]} ({kind}: {100 * missing:.0f} % of its torque missing; {over})"
    if verdict == Verdict.AMBIGUOUS:
        return f"motor fault, joint ambiguous (columns of N_A^T alike, near a singularity): {shares}; {over}"
    return f"model residual no single motor explains (best: {shares or 'none'}); {over}"
