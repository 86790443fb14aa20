"""The automatic mode's choice for any described pair, over all its admissible schemes at once
(control/switching.best_scheme for NAO's, one scheme at a time).

Over a reference ahead [(t, q, qd, qdd)], the basis N and Gamma are computed once per sample,
so N^T Gamma is shared, and every scheme's torques come from one expansion of minors
(model/every_scheme_torques.py): each candidate costs its share of one batched computation,
not its own m x m solves. The ranking runs on at most :data:`RANKING_SAMPLES` samples of the
reference, evenly spaced with both ends (the expansion's cost grows with the samples: Baxter's
3003 schemes over 200 samples took 0.23 s, over 10 about 12 ms). The candidates are ranked by
that predicted eta (eq. 48, the trapezoid); each tried in that order is then judged on the
whole reference, with its own m x m solves per sample (N_A^T tau_A = N^T Gamma): its margin
(the smallest singular value of N_A) at least ``margin``, its torques within the peaks, and a
saving of more than ``threshold`` against the current scheme's eta on the whole reference. The
first that passes is the choice. So the solves and SVDs run for the schemes tried, not for the
thousands ranked.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from nao_coop_dynamics.model.every_scheme_torques import EverySchemeTorques
from nao_coop_dynamics.model.pair_dynamics import PairDynamics

RANKING_SAMPLES = 10  # of the reference, for the ranking; the choice is judged on all of them


@dataclass(frozen=True)
class PairChoice:
    """The choice (None: stay) and what it was judged on: the current scheme's predicted eta,
    the chosen one's, the saving (a fraction), and the candidates tried before it."""

    scheme: tuple[int, ...] | None
    current_eta: float
    best_eta: float
    saving: float
    tried: int


class PairAutoChoice:
    """The automatic choice among ``admissible`` (m-joint schemes, description order) on ``dynamics``.

    Args:
        dynamics: the pair's CLIDM on the model of the object held (PairDynamics).
        admissible: the admissible schemes (sorted joint indices).
        peaks: each joint's peak torque [N m], description order.
    """

    def __init__(self, dynamics: PairDynamics, admissible: list[tuple[int, ...]], peaks: np.ndarray):
        self.dynamics, self.peaks = dynamics, np.asarray(peaks, dtype=float)
        self.schemes = [tuple(int(j) for j in s) for s in admissible]
        self.m = len(self.schemes[0])
        self.torques = EverySchemeTorques(dynamics.pair.n, self.m, np.array(self.schemes))
        self.index = {s: i for i, s in enumerate(self.schemes)}

    def predictions(self, reference) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Every scheme's predicted eta and largest |tau| / peak over ``reference``, and the basis.

        Args:
            reference: [(t, q, qd, qdd)] closed states ahead, at least two.

        Returns:
            (eta (S,), peak ratio (S,), N (T, n, m)); eta is inf where det N_A vanishes.
        """
        whole = _Whole(self, reference)
        eta, ratio = self.ranked(whole.t, whole.basis, whole.projected)
        return eta, ratio, whole.basis

    def ranked(self, t: np.ndarray, basis: np.ndarray, projected: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Every scheme's eta and peak ratio from the samples' N (T, n, m) and N^T Gamma (T, m)."""
        tau, _ = self.torques(basis, projected)  # (S, m, T)
        with np.errstate(invalid="ignore", over="ignore"):
            eta = np.trapezoid(np.sum(tau**2, axis=1), t, axis=1)
            ratio = (np.max(np.abs(tau), axis=2) / self.peaks[self.torques.schemes]).max(axis=1)
        eta[~np.isfinite(eta)] = np.inf
        return eta, ratio

    def choose(self, current: tuple[int, ...], reference, margin: float, threshold: float) -> PairChoice:
        """The automatic mode's choice (module docstring).

        Args:
            current: the scheme running (one of ``admissible``).
            reference: [(t, q, qd, qdd)] the closed states ahead, at least two.
            margin: the least smallest singular value of N_A allowed along the reference.
            threshold: the least saving (a fraction of the current eta) worth a switch.

        Raises:
            ValueError: ``current`` is not an admissible scheme.
        """
        if tuple(current) not in self.index:
            raise ValueError(f"the current scheme {tuple(current)} is not one of the admissible ones")
        whole = _Whole(self, reference)  # N and N^T Gamma once: the ranking takes its samples from them
        keep = thinned(list(range(len(reference))), RANKING_SAMPLES)
        ranked_eta, _ = self.ranked(whole.t[keep], whole.basis[keep], whole.projected[keep])
        current_eta, _, _ = whole.judge(tuple(current))
        tried = 0
        for s in np.argsort(ranked_eta, kind="stable"):
            if not ranked_eta[s] < ranked_eta[self.index[tuple(current)]]:
                break  # ranked: nothing below saves anything
            tried += 1
            eta, ratio, sigma = whole.judge(self.schemes[s])
            if ratio > 1.0 or sigma < margin or not eta < current_eta:
                continue
            saving = 1.0 - eta / current_eta if current_eta > 0 else 0.0
            if saving <= threshold:
                continue  # on the whole reference the order may differ from the ranking's
            return PairChoice(self.schemes[s], current_eta, eta, float(saving), tried)
        return PairChoice(None, current_eta, current_eta, 0.0, tried)


def thinned(reference: list, most: int) -> list:
    """At most ``most`` samples of ``reference``, evenly spaced, the first and the last kept."""
    if len(reference) <= most:
        return list(reference)
    return [reference[int(k)] for k in np.unique(np.linspace(0, len(reference) - 1, most).round())]


class _Whole:
    """A scheme judged on the whole reference: N and N^T Gamma once, then per scheme its torques
    (one m x m solve per sample), eta, largest |tau| / peak and smallest sigma of N_A."""

    def __init__(self, choice: PairAutoChoice, reference):
        dynamics, m = choice.dynamics, choice.m
        self.peaks, self.t = choice.peaks, np.array([r[0] for r in reference])
        self.basis = dynamics.bases([r[1] for r in reference], m)
        gamma = np.stack([dynamics.tree_torques(q, qd, qdd) for _, q, qd, qdd in reference])
        self.projected = np.einsum("tnm,tn->tm", self.basis, gamma)

    def judge(self, scheme: tuple[int, ...]) -> tuple[float, float, float]:
        """(eta, peak ratio, sigma) of ``scheme``; eta inf where N_A is singular."""
        rows = self.basis[:, list(scheme), :]  # (T, m, m): N_A
        sigma = float(np.linalg.svd(rows, compute_uv=False)[:, -1].min())
        try:
            tau = np.linalg.solve(np.transpose(rows, (0, 2, 1)), self.projected[..., None])[..., 0]
        except np.linalg.LinAlgError:
            return np.inf, np.inf, sigma
        with np.errstate(invalid="ignore", over="ignore"):
            eta = float(np.trapezoid(np.sum(tau**2, axis=1), self.t))
            ratio = float((np.abs(tau) / self.peaks[list(scheme)]).max())
        return (eta if np.isfinite(eta) else np.inf), ratio, sigma
