"""The study of a described pair with k > m motors: what the extra motors buy on the same motion.

Each trajectory is the shared mode's (study/pair_study.shared_motion: same seed, same case, the
end scheme's path). On it every admissible m-joint scheme has its torques (the CLIDM, one
expansion of minors), and every k-joint set R that contains an admissible scheme distributes
torques over its motors (distribution/torque_distribution.distribute, N_R^T tau_R = N^T Gamma):

- ``eta_free``: least power, unbounded. A contained scheme's torques (zero on R's other joints)
  are one of R's solutions, so eta_free <= the best contained scheme's eta on the motion;
- ``eta``: least power within the motors' peak torques (ProxQP where a bound is active);
  NaN where no torque within the peaks serves a sample (``infeasible``);
- with a squeeze s > 0, ``eta_squeeze``: the same, within the peaks too, with the internal wrench
  held at a squeeze of s newtons between the tips (model/pair_internal_wrench.py; NaN where no
  torque within the peaks serves a sample), least squares over its six
  components, and ``squeeze_miss``, the largest distance of the internal force reached from the
  squeeze's along the path [N]: 0 only when the k - m internal directions can reach it.

The best contained scheme is the one of least eta on the motion; ``best_scheme_peak_ratio`` its
largest |tau_j| over the peak torque (above 1: the set may serve what the scheme cannot).

A row per (trajectory, set): the set's mask and its best contained scheme's, their etas and
the statuses. Pure apart from the workers (study/study_jobs.py).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from nao_coop_dynamics.distribution.torque_distribution import INFEASIBLE, InternalModel, distribute
from nao_coop_dynamics.model.eta_weights import eta_variant
from nao_coop_dynamics.model.every_scheme_torques import EverySchemeTorques
from nao_coop_dynamics.model.pair_internal_wrench import PairInternalWrench
from nao_coop_dynamics.study.pair_study import scheme_torques, shared_motion
from nao_coop_dynamics.study.study_jobs import run_jobs
from nao_coop_kinematics.analysis.fault_census import contains_admissible_table
from nao_coop_kinematics.analysis.pair_census import ADMISSIBLE_SIGMA
from nao_coop_kinematics.closure.pair_closure import closed_initial
from nao_coop_kinematics.model.arm_pair import ArmPair, build_arm_pair, peak_torques
from nao_coop_kinematics.model.robot_description import RobotDescription
from nao_coop_kinematics.schemes import joint_mask

SETS_PER_CALL = 64  # sets per batched distribution: bounds its arrays (Baxter: 2002 sets x 200 samples)
NO_MOTION = {  # a trajectory whose motion could not be followed: every set's row
    "status": "motion_failure",
    "best_scheme": "",
    "eta_best_scheme": float("nan"),
    "best_scheme_peak_ratio": float("nan"),
    "eta_free": float("nan"),
    "eta": float("nan"),
    "eta_squeeze": float("nan"),
    "squeeze_miss": float("nan"),
}


@dataclass(frozen=True)
class PairRedundantSettings:
    """trajectories, seed; actuated: k > m; samples per trajectory; squeeze [N], 0: none;
    workers, scheduler (study_jobs); t_final: None for the description's; eta: its variant."""

    trajectories: int
    seed: int
    actuated: int
    samples: int
    squeeze: float = 0.0
    workers: int | None = None
    scheduler: str | None = None
    t_final: float | None = None
    eta: str = "paper"


def redundant_sets(n: int, admissible: list[tuple[int, ...]], k: int) -> list[tuple[int, ...]]:
    """The k-joint sets that contain an admissible scheme (lexicographic)."""
    contains = contains_admissible_table([sum(1 << j for j in s) for s in admissible], n)
    return [s for s in itertools.combinations(range(n), k) if contains[sum(1 << j for j in s)]]


def _eta(tau: np.ndarray, weights: np.ndarray, t: np.ndarray) -> np.ndarray:
    """eta of (..., samples, k) torques with (..., k) weights: the trapezoid, as power.power_loss."""
    return np.trapezoid(np.sum(weights[..., None, :] * tau**2, axis=-1), t, axis=-1)


def _set_row(index, pair, admissible, schemes, actuated, t, w, bounded, squeezed, g) -> dict:
    """Set ``actuated``'s row from the g-th entry of the batched distributions; ``schemes``: the
    admissible schemes' (bit masks, eta on the motion, peak ratio)."""
    scheme_bits, scheme_eta, scheme_peak = schemes
    if np.any(bounded.sigma[g] <= ADMISSIBLE_SIGMA):
        status = "singular"  # the set contains an admissible scheme: only at a special sample
    elif np.any(bounded.status[g] == INFEASIBLE):
        status = "infeasible"
    else:
        status = "ok"
    bits = sum(1 << int(j) for j in actuated)
    best = min((s for s, b in enumerate(scheme_bits) if b & bits == b), key=lambda s: scheme_eta[s])
    row = {
        "trajectory": index,
        "set": joint_mask(tuple(int(j) for j in actuated), pair.n, pair.n_first),
        "status": status,
        "best_scheme": joint_mask(admissible[best], pair.n, pair.n_first),
        "eta_best_scheme": float(scheme_eta[best]) if np.isfinite(scheme_eta[best]) else np.nan,
        "best_scheme_peak_ratio": float(scheme_peak[best]) if np.isfinite(scheme_eta[best]) else np.nan,
        "eta_free": float(_eta(bounded.tau_free[g], w, t)) if status != "singular" else np.nan,
        "eta": float(_eta(bounded.tau[g], w, t)) if status == "ok" else np.nan,
        "eta_squeeze": np.nan,
        "squeeze_miss": np.nan,
    }
    if squeezed is not None and status != "singular" and not np.any(squeezed.status[g] == INFEASIBLE):
        row["eta_squeeze"] = float(_eta(squeezed.tau[g], w, t))
        row["squeeze_miss"] = float(np.max(np.linalg.norm(squeezed.missing[g][:, :3], axis=-1)))
    return row


def redundant_trajectory(
    pair: ArmPair, admissible, sets, torques: EverySchemeTorques, index: int, settings: PairRedundantSettings
) -> list[dict]:
    """Every set's row on trajectory ``index`` (module docstring)."""
    motion = shared_motion(pair, admissible, index, settings)
    masks = [joint_mask(s, pair.n, pair.n_first) for s in sets]
    if motion is None:
        return [{"trajectory": index, "set": mask, **NO_MOTION} for mask in masks]
    t, weights, peaks = motion.path.t, eta_variant(pair, settings.eta).weights, peak_torques(pair)
    tau_schemes, singular = scheme_torques(motion, torques)
    scheme_weights = weights[torques.schemes]
    scheme_eta = _eta(np.swapaxes(tau_schemes, 1, 2), scheme_weights, t)
    scheme_eta[singular] = np.inf
    scheme_bits = [sum(1 << j for j in s) for s in admissible]
    scheme_peak = (np.max(np.abs(tau_schemes), axis=2) / peaks[torques.schemes]).max(axis=1)
    schemes = (scheme_bits, scheme_eta, scheme_peak)
    target = None
    if settings.squeeze > 0:
        wrench = PairInternalWrench(pair, motion.case.model)
        path = motion.path
        affine = [
            wrench.affine(q, qd, qdd, g, range(pair.n))
            for q, qd, qdd, g in zip(path.q, path.qd, path.qdd, motion.gamma)
        ]
        offset, full_map = np.stack([a[0] for a in affine]), np.stack([a[1] for a in affine])
        target = np.stack([wrench.squeeze(q, settings.squeeze) for q in path.q])
    rows = []
    for first in range(0, len(sets), SETS_PER_CALL):
        chunk = np.array(sets[first : first + SETS_PER_CALL])
        # one batch per chunk when every set weighs its motors alike (eq. 48), else set by set
        groups = [np.arange(len(chunk))] if np.all(weights == weights[0]) else [[i] for i in range(len(chunk))]
        for group in groups:
            joints = chunk[group]  # (sets, k)
            w = weights[joints[0]]
            n_act = np.swapaxes(motion.basis[:, joints, :], 0, 1)  # (sets, samples, k, m)
            force = np.broadcast_to(motion.force, (len(joints),) + motion.force.shape)
            bound = peaks[joints][:, None, :]
            bounded = distribute(n_act, force, w, -bound, bound, stop_at_infeasible=True)  # tau_free: unbounded
            squeezed = None
            if target is not None:
                mapping = np.moveaxis(full_map[:, :, joints], 2, 0)  # (sets, samples, 6, k)
                model = InternalModel(np.broadcast_to(offset, mapping.shape[:-1]), mapping)
                wanted = np.broadcast_to(target, mapping.shape[:-1])  # per set and sample, as the QPs index it
                squeezed = distribute(
                    n_act,
                    force,
                    w,
                    -bound,
                    bound,
                    internal=model,
                    target=wanted,
                    stop_at_infeasible=True,
                    length_scale=pair.length_scale,
                )
            for g, actuated in zip(range(len(joints)), joints):
                rows.append(_set_row(index, pair, admissible, schemes, actuated, t, w, bounded, squeezed, g))
    return rows


_WORKER: dict = {}


def _init_worker(description: RobotDescription, admissible, sets, settings: PairRedundantSettings):
    pair = closed_initial(build_arm_pair(description))
    torques = EverySchemeTorques(pair.n, len(admissible[0]), np.array(admissible))
    _WORKER.update(pair=pair, admissible=admissible, sets=sets, settings=settings, torques=torques)


def _run_trajectory(index: int) -> list[dict]:
    w = _WORKER
    return redundant_trajectory(w["pair"], w["admissible"], w["sets"], w["torques"], index, w["settings"])


def run_pair_redundant_study(
    pair: ArmPair,
    admissible: list[tuple[int, ...]],
    settings: PairRedundantSettings,
    progress=False,
    on_plan=None,
    store=None,
) -> tuple[list[tuple[int, ...]], list[dict]]:
    """The sets studied and every trajectory's rows, in trajectory order.

    Raises:
        ValueError: no ``study:`` draws, or k not above the mobility.
    """
    m = len(admissible[0])
    if pair.description.study is None:
        raise ValueError(f"{pair.name}: the description has no study: block (the draws of the random paths)")
    if not m < settings.actuated <= pair.n:
        raise ValueError(f"--actuated {settings.actuated}: sets of more motors are {m + 1} to {pair.n} for {pair.name}")
    sets = redundant_sets(pair.n, admissible, settings.actuated)
    init_args = (pair.description, [tuple(s) for s in admissible], sets, settings)
    results = run_jobs(
        _init_worker,
        init_args,
        _run_trajectory,
        list(range(settings.trajectories)),
        settings.workers,
        settings.scheduler,
        progress,
        on_plan,
        store,
    )
    return sets, [row for rows in results for row in rows]


def ratios_to_best_scheme(rows: list[dict]) -> list[float]:
    """Each row's least-power eta over its best contained scheme's, where both are numbers."""
    ratios = (r["eta_free"] / r["eta_best_scheme"] for r in rows if r["eta_best_scheme"] > 0)
    return [x for x in ratios if np.isfinite(x)]


def _median(values) -> float:
    finite = [v for v in values if np.isfinite(v)]
    return float(np.median(finite)) if finite else float("nan")


def set_summary(rows: list[dict]) -> list[dict]:
    """Per set: trajectories served within the peaks (and of them, those its best contained scheme
    served above a peak torque), the medians of eta, of eta over the best contained scheme's and
    of the squeeze's miss (over the rows that have them); sorted by median eta (the sets never
    served last)."""
    by_set: dict[str, list[dict]] = {}
    for row in rows:
        by_set.setdefault(row["set"], []).append(row)
    out = []
    for mask, group in by_set.items():
        ok = [r for r in group if r["status"] == "ok"]
        out.append(
            {
                "set": mask,
                "trajectories": len(group),
                "within_peaks": len(ok),
                "median_eta": _median([r["eta"] for r in ok]),
                "median_ratio_to_best_scheme": _median(ratios_to_best_scheme(group)),
                "served_over_best_scheme_peak": int(sum(r["best_scheme_peak_ratio"] > 1.0 for r in ok)),
                "median_squeeze_miss": _median([r["squeeze_miss"] for r in group]),
            }
        )
    out.sort(key=lambda s: (np.isnan(s["median_eta"]), s["median_eta"]))
    return out
