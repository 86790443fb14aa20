"""The automatic mode's choice for any described pair, over all its admissible schemes at once
(control/switching.best_scheme for NAO's, one scheme at a time).

Over a reference ahead [(t, q, qd, qdd)], the basis N and Gamma are computed once per sample,
so N^T Gamma is shared, and every scheme's torques come from one expansion of minors
(model/every_scheme_torques.py): each candidate costs its share of one batched computation,
not its own m x m solves. The candidates are ranked by predicted eta (eq. 48, the trapezoid);
the conditions are checked in that order and the first that passes is the choice: its margin
(the smallest singular value of N_A along the reference) at least ``margin``, its torques
within the peaks, and a saving of more than ``threshold`` against the current scheme. So the
SVDs run for the schemes tried, not for the thousands ranked (Baxter: 3003).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from nao_coop_dynamics.model.every_scheme_torques import EverySchemeTorques
from nao_coop_dynamics.model.pair_dynamics import PairDynamics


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
        t = np.array([r[0] for r in reference])
        basis = np.stack([self.dynamics.basis(q, self.m) for _, q, _, _ in reference])
        gamma = np.stack([self.dynamics.tree_torques(q, qd, qdd) for _, q, qd, qdd in reference])
        tau, _ = self.torques(basis, np.einsum("tnm,tn->tm", basis, gamma))  # (S, m, T)
        with np.errstate(invalid="ignore", over="ignore"):
            eta = np.trapezoid(np.sum(tau**2, axis=1), t, axis=1)
            ratio = (np.max(np.abs(tau), axis=2) / self.peaks[self.torques.schemes]).max(axis=1)
        eta[~np.isfinite(eta)] = np.inf
        return eta, ratio, basis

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
        eta, ratio, basis = self.predictions(reference)
        current_eta = float(eta[self.index[tuple(current)]])
        tried = 0
        for s in np.argsort(eta, kind="stable"):
            if not eta[s] < current_eta:
                break  # ranked: nothing below saves anything
            tried += 1
            if ratio[s] > 1.0:
                continue
            sigma = np.linalg.svd(basis[:, list(self.schemes[s]), :], compute_uv=False)[:, -1].min()
            if sigma < margin:
                continue
            saving = 1.0 - eta[s] / current_eta if current_eta > 0 else 0.0
            if saving <= threshold:
                break  # the best feasible one saves too little: so does every one after it
            return PairChoice(self.schemes[s], current_eta, float(eta[s]), float(saving), tried)
        return PairChoice(None, current_eta, current_eta, 0.0, tried)
