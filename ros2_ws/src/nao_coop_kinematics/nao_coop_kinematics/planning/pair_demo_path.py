"""A closed demo motion for a described pair: from a closed configuration out and back along a
direction the loop allows, the actuated joints on quintics (reference.quintic, Appendix C), the
dependent ones by closure at every sample. The path is closed in joint space, so it serves every
scheme alike: a switch changes which joints the motors drive, not the reference. Pure.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from nao_coop_kinematics.closure.pair_closure import PairClosure
from nao_coop_kinematics.closure.pair_constraint import motion_basis
from nao_coop_kinematics.model.arm_pair import ArmPair
from nao_coop_kinematics.planning.reference import PlanningError, quintic

CLOSED = 1e-10  # [m, rad] a sample's closure residual above this: the path is refused


@dataclass(frozen=True)
class PairPath:
    """Samples (t [s], q [rad], qd [rad/s], qdd [rad/s^2]), each (samples, N) but t, description order."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray


def demo_step(
    pair: ArmPair, scheme: tuple[int, ...], amplitude: float, closure: PairClosure | None = None
) -> np.ndarray:
    """The actuated joints' move at the demo's turn: the motion basis' first direction at the
    initial configuration, scaled so that its largest joint moves ``amplitude`` [rad] (on every
    joint: a scheme near its singularity moves no faster), restricted to ``scheme``. Of its two
    senses, the one that keeps further from the scheme's singularities on the way (the smallest
    sigma of J_c,D at a few closed points; SO-101's first sense nears one within 0.15 rad).
    ``closure``: the pair's, when the caller has one (it keeps Pinocchio's data).

    Raises:
        PlanningError: the initial configuration is a special one (J_c loses rank there).
    """
    a = list(scheme)
    basis = motion_basis(pair, pair.model.createData(), pair.q_initial, len(a))
    if basis is None:
        raise PlanningError(f"{pair.name}: the initial configuration is a special one: no demo path")
    direction = basis[:, 0]
    step = (amplitude * direction / np.abs(direction).max())[a]
    closure = PairClosure(pair) if closure is None else closure
    return max((step, -step), key=lambda s: _least_sigma(closure, a, s))


def _least_sigma(closure: PairClosure, actuated: list[int], step: np.ndarray, points: int = 8) -> float:
    """The smallest sigma of J_c,D along the closed move ``step`` of ``actuated`` (0 where it
    does not close)."""
    pair = closure.pair
    q = pair.q_initial.copy()
    dependent = [j for j in range(pair.n) if j not in actuated]
    least = np.inf
    for r in np.linspace(0.0, 1.0, points)[1:]:
        solved = closure.solve(tuple(actuated), pair.q_initial[actuated] + r * step, q)
        if not solved.residual < CLOSED:
            return 0.0
        q = solved.q
        least = min(least, closure.dependent_sigma(closure.jacobian(q), dependent))
    return least


def demo_path(pair: ArmPair, scheme: tuple[int, ...], seconds: float, amplitude: float, rate: float) -> PairPath:
    """Out and back in ``seconds``: the actuated joints of ``scheme`` along the motion basis' first
    direction at the initial configuration, the largest joint's move on it ``amplitude`` [rad] at
    the turn (to first order: the closure bends it).

    Args:
        pair: the arms, their loop closed at ``pair.q_initial``.
        scheme: the joints that parametrize the path (m of them: their motion fixes the others).
        seconds: the whole motion [s], out then back.
        amplitude: the largest joint's excursion along the direction [rad].
        rate: the samples per second [Hz].

    Raises:
        PlanningError: the loop does not close along it (a special configuration, or too far).
    """
    closure, a = PairClosure(pair), list(scheme)
    step = demo_step(pair, scheme, amplitude, closure)
    t = np.arange(0.0, seconds + 0.5 / rate, 1.0 / rate)
    half = seconds / 2.0
    out, back = quintic(t, half), quintic(t - half, half)
    r = np.where(t <= half, out[0], 1.0 - back[0])
    rd = np.where(t <= half, out[1], -back[1])
    rdd = np.where(t <= half, out[2], -back[2])
    q = pair.q_initial.copy()
    qs, qds, qdds = [], [], []
    for k in range(len(t)):
        solved = closure.solve(tuple(a), pair.q_initial[a] + r[k] * step, q)
        if not solved.residual < CLOSED:
            raise PlanningError(
                f"{pair.name}: the demo path does not close at {t[k]:.2f} s (amplitude {amplitude} rad)"
            )
        q = solved.q
        qd = closure.rates(q, rd[k] * step, tuple(a))
        qs.append(q.copy())
        qds.append(qd)
        qdds.append(closure.accelerations(q, qd, rdd[k] * step, tuple(a)))
    return PairPath(t, np.array(qs), np.array(qds), np.array(qdds))
