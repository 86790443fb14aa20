"""The study of any described pair: the power loss eta (eq. 48) over random trajectories for
every admissible scheme, in one of two modes.

- ``per-scheme`` (the paper's study): each scheme's actuated joints follow their own quintic
  between the case's two ends (study/pair_trajectory.py), so the full-joint motion differs per
  scheme; the closure is solved per scheme and sample.
- ``shared``: one motion per trajectory, the same for every scheme: the case's end scheme's
  path. The closure is solved once per sample, Gamma and N once, and every scheme's torques
  come from one expansion of minors (model/every_scheme_torques.py). The motion is a scheme's
  path, not a quintic in the object's pose: with m < 6 (NAO, SO-101) such a pose path is not
  one the loop can follow, and with m > 6 it leaves the arms' self-motion undecided.

A row per (trajectory, scheme): its status ("ok", "singular": N_A singular at a sample of the
shared motion, or a path's status, study/pair_trajectory.py), eta [N^2 m^2 s] (NaN unless ok)
and ``peak_ratio``, the largest |tau_j| / peak torque_j along it.

Pure apart from the workers (study/study_jobs.py): each trajectory's draws come from its own
seed, so a study gives the same rows on any number of workers.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from nao_coop_dynamics.model.eta_weights import eta_variant
from nao_coop_dynamics.model.every_scheme_torques import EverySchemeTorques
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_dynamics.study.pair_path_kernel import PairPathKernel
from nao_coop_dynamics.study.pair_trajectory import PairCase, PairPath, pair_case
from nao_coop_dynamics.study.study_jobs import run_jobs
from nao_coop_kinematics.analysis.pair_census import ADMISSIBLE_SIGMA
from nao_coop_kinematics.closure.pair_closure import closed_initial
from nao_coop_kinematics.model.arm_pair import ArmPair, build_arm_pair, peak_torques
from nao_coop_kinematics.model.robot_description import RobotDescription
from nao_coop_kinematics.schemes import joint_mask

MODES = ("per-scheme", "shared")
# ``auto`` runs per-scheme paths up to this many (trajectories x schemes): a path of 200 samples
# costs 2-4 ms in the compiled kernel here (bench/bench_pair_study.py), so about 3 minutes on
# 2 cores; Baxter's 300 x 3003 would take most of an hour, the shared mode under two minutes
AUTO_PER_SCHEME_PATHS = 100_000
MOTION_ATTEMPTS = 10  # cases drawn for a trajectory before its shared motion is given up
# the shared mode streams every scheme's torques through memory: on this 2-core machine two
# workers each ran at half speed (Baxter's 300 trajectories: 98 s on 2 workers, 71 s in one
# process), so by default it stays in one process; --workers still asks for more
SHARED_ONE_PROCESS = "the shared mode is memory-bound: a second worker slows it here"


@dataclass(frozen=True)
class PairStudySettings:
    """trajectories, seed; mode: one of MODES; samples per trajectory; workers (1: this process;
    None: chosen by the size of the job);
    scheduler: an existing Dask cluster's address; t_final [s]: None for the description's."""

    trajectories: int
    seed: int
    mode: str
    samples: int
    workers: int | None = 1
    scheduler: str | None = None
    t_final: float | None = None
    eta: str = "paper"  # model/eta_weights.VARIANTS


def choose_mode(requested: str, trajectories: int, schemes: int) -> tuple[str, str]:
    """The mode to run and why, for ``requested`` (``auto`` or one of MODES)."""
    if requested != "auto":
        return requested, "requested"
    paths = trajectories * schemes
    if paths > AUTO_PER_SCHEME_PATHS:
        return "shared", f"auto: {paths} per-scheme paths would be more than {AUTO_PER_SCHEME_PATHS}"
    return "per-scheme", f"auto: {paths} per-scheme paths, at most {AUTO_PER_SCHEME_PATHS}"


@functools.cache
def _masks(n: int, n_first: int, schemes: tuple[tuple[int, ...], ...]) -> tuple[str, ...]:
    return tuple(joint_mask(s, n, n_first) for s in schemes)  # once per study: 3003 strings cost 50 ms


def _rows(index: int, pair: ArmPair, schemes, statuses, etas, ratios) -> list[dict]:
    masks = _masks(pair.n, pair.n_first, tuple(tuple(s) for s in schemes))
    return [
        {"trajectory": index, "scheme": mask, "status": str(status), "eta": float(eta), "peak_ratio": float(ratio)}
        for mask, status, eta, ratio in zip(masks, statuses, etas, ratios)
    ]


def per_scheme_trajectory(pair: ArmPair, admissible, index: int, settings: PairStudySettings) -> list[dict]:
    """One trajectory under every scheme, each on its own path (the compiled kernel,
    study/pair_path_kernel.py; study/pair_trajectory.evaluate is its reference)."""
    draws = pair.description.study
    case = pair_case(pair, admissible, draws, np.random.default_rng([settings.seed, index]))
    kernel = PairPathKernel(pair, case, peak_torques(pair), eta_variant(pair, settings.eta).weights)
    statuses, etas, ratios = [], [], []
    for scheme in admissible:
        path, ratio = kernel.evaluate(scheme, settings.t_final or draws.t_final, settings.samples)
        statuses.append(path.status)
        etas.append(path.eta)
        ratios.append(ratio)
    return _rows(index, pair, admissible, statuses, etas, ratios)


@dataclass(frozen=True)
class SharedMotion:
    """One trajectory's shared motion (module docstring) and what every scheme's torques need:
    the path (its samples), the basis N (samples, N, m), Gamma (samples, N), b = N^T Gamma."""

    case: PairCase
    path: PairPath
    basis: np.ndarray
    gamma: np.ndarray
    force: np.ndarray


def shared_motion(pair: ArmPair, admissible, index: int, settings) -> SharedMotion | None:
    """The motion of trajectory ``index``: its end scheme's path, another case drawn when that
    path fails (up to MOTION_ATTEMPTS); None when none can be followed."""
    draws = pair.description.study
    rng = np.random.default_rng([settings.seed, index])
    peaks = peak_torques(pair)
    for _ in range(MOTION_ATTEMPTS):
        case = pair_case(pair, admissible, draws, rng)
        kernel = PairPathKernel(pair, case, peaks)
        path, _ = kernel.evaluate(case.end_scheme, settings.t_final or draws.t_final, settings.samples, True)
        if path.status == "ok":
            break
    else:
        return None
    dynamics = PairDynamics(pair, case.model)
    m = len(admissible[0])
    basis = np.stack([dynamics.basis(q, m) for q in path.q])
    gamma = np.stack([dynamics.tree_torques(q, qd, qdd) for q, qd, qdd in zip(path.q, path.qd, path.qdd)])
    return SharedMotion(case, path, basis, gamma, np.einsum("tnm,tn->tm", basis, gamma))


def motion_within_peaks(pair: ArmPair, admissible, rate: float, seed: int = 1, tries: int = 20) -> SharedMotion | None:
    """The first of the study's shared motions (trajectories 0, 1, ... of ``seed``) sampled at
    ``rate`` [Hz] whose torques stay within the peaks (a random box may ask more than a robot's
    motors give); None when none of ``tries`` does."""
    samples = int(round(rate * pair.description.study.t_final)) + 1
    settings = PairStudySettings(trajectories=1, seed=seed, mode="shared", samples=samples)
    peaks = peak_torques(pair)
    for index in range(tries):
        motion = shared_motion(pair, admissible, index, settings)
        if motion is not None and np.max(np.abs(motion.path.tau) / peaks) <= 1.0:
            return motion
    return None


def scheme_torques(motion: SharedMotion, torques: EverySchemeTorques) -> tuple[np.ndarray, np.ndarray]:
    """Every scheme's torques on the motion (schemes, samples, m) and which are singular there."""
    tau, det = torques(motion.basis, motion.force)
    singular = np.zeros(len(torques.schemes), dtype=bool)
    for s, k in zip(*np.nonzero(np.abs(det) <= ADMISSIBLE_SIGMA)):  # |det| bounds sigma_min from below
        sigma = np.linalg.svd(motion.basis[k][torques.schemes[s]], compute_uv=False)[-1]
        singular[s] |= sigma <= ADMISSIBLE_SIGMA
    return tau, singular


def shared_trajectory(pair: ArmPair, admissible, torques: EverySchemeTorques, index: int, settings) -> list[dict]:
    """One trajectory's shared motion (module docstring), every scheme's torques on it."""
    motion = shared_motion(pair, admissible, index, settings)
    if motion is None:
        nan = [float("nan")] * len(admissible)
        return _rows(index, pair, admissible, ["motion_failure"] * len(admissible), nan, nan)
    peaks, path = peak_torques(pair), motion.path
    tau, singular = scheme_torques(motion, torques)
    weights = eta_variant(pair, settings.eta).weights[torques.schemes][:, :, None]
    etas = np.trapezoid(np.sum(weights * tau**2, axis=1), path.t, axis=1)  # power.power_loss, every scheme
    ratios = np.max(np.abs(tau), axis=2) / peaks[torques.schemes]
    ratios = ratios.max(axis=1)
    etas[singular], ratios[singular] = np.nan, np.nan
    statuses = ["singular" if s else "ok" for s in singular]
    return _rows(index, pair, admissible, statuses, etas, ratios)


_WORKER: dict = {}


def _init_worker(description: RobotDescription, admissible: list[tuple[int, ...]], settings: PairStudySettings):
    pair = closed_initial(build_arm_pair(description))
    torques = None
    if settings.mode == "shared":
        torques = EverySchemeTorques(pair.n, len(admissible[0]), np.array(admissible))
    _WORKER.update(pair=pair, admissible=admissible, settings=settings, torques=torques)


def _run_trajectory(index: int) -> list[dict]:
    pair, admissible, settings = _WORKER["pair"], _WORKER["admissible"], _WORKER["settings"]
    if settings.mode == "shared":
        return shared_trajectory(pair, admissible, _WORKER["torques"], index, settings)
    return per_scheme_trajectory(pair, admissible, index, settings)


def run_pair_study(
    pair: ArmPair,
    admissible: list[tuple[int, ...]],
    settings: PairStudySettings,
    progress: bool = False,
    on_plan=None,
    store=None,
) -> list[dict]:
    """Every trajectory's rows, in trajectory order.

    Args:
        pair: the robot (its description is sent to the workers, which build it again).
        admissible: the schemes studied (sorted joint indices, description order).
        settings: see :class:`PairStudySettings`; ``mode`` one of MODES.
        progress: a progress bar on stderr.

    Raises:
        ValueError: the description has no ``study:`` draws, or an unknown mode.
    """
    if pair.description.study is None:
        raise ValueError(f"{pair.name}: the description has no study: block (the draws of the random paths)")
    if settings.mode not in MODES:
        raise ValueError(f"unknown study mode {settings.mode!r}: expected one of {', '.join(MODES)}")
    jobs = list(range(settings.trajectories))
    init_args = (pair.description, [tuple(s) for s in admissible], settings)
    results = run_jobs(
        _init_worker,
        init_args,
        _run_trajectory,
        jobs,
        settings.workers,
        settings.scheduler,
        progress,
        on_plan,
        store,
        SHARED_ONE_PROCESS if settings.mode == "shared" else "",
    )
    return [row for rows in results for row in rows]


def scheme_summary(rows: list[dict], bands: tuple[float, ...]) -> list[dict]:
    """Per scheme: trajectories ok, eta's median and its counts per band (edges ``bands``),
    trajectories above a peak torque; sorted by median eta (the schemes never ok last)."""
    by_scheme: dict[str, list[dict]] = {}
    for row in rows:
        by_scheme.setdefault(row["scheme"], []).append(row)
    edges = np.array(bands)
    summary = []
    for scheme, group in by_scheme.items():
        etas = np.array([r["eta"] for r in group if r["status"] == "ok"])
        counts = np.bincount(np.searchsorted(edges, etas, side="right"), minlength=len(edges) + 1)
        summary.append(
            {
                "scheme": scheme,
                "trajectories": len(group),
                "ok": int(len(etas)),
                "median_eta": float(np.median(etas)) if len(etas) else float("nan"),
                "above_peak_torque": int(sum(r["peak_ratio"] > 1.0 for r in group if r["status"] == "ok")),
                "bands": counts.tolist(),
            }
        )
    summary.sort(key=lambda s: (np.isnan(s["median_eta"]), s["median_eta"]))
    return summary
