"""``nao-coop study``'s interruptions: the finished trajectories kept (study/job_store.py), one
line on Ctrl-C saying what was kept, and ``--resume`` to run only the rest."""

from __future__ import annotations

import pathlib
import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass

from nao_coop_dynamics.study.job_store import PARTIAL, JobStore, StoreError
from nao_coop_dynamics.study.study_jobs import WorkerPlan
from nao_coop_kinematics.cli.support import UsageError

INTERRUPTED = 130  # the shell's code for a Ctrl-C


def open_store(out: pathlib.Path, settings: dict, resume: bool) -> JobStore:
    """The store of this study in ``out``; a resume that does not match is a UsageError."""
    try:
        return JobStore(out, settings, resume)
    except StoreError as error:
        raise UsageError(str(error)) from None


def interrupted(store: JobStore, total: int, out: pathlib.Path) -> int:
    """Say in one line what an interrupted study kept; the exit code."""
    kept = len(store.done())
    print(
        f"nao-coop: study interrupted: {kept} of {total} trajectories kept in {out / PARTIAL}; "
        "the same command with --resume runs the rest",
        file=sys.stderr,
    )
    return INTERRUPTED


@dataclass(frozen=True)
class KeptRun:
    """A study that ran to its end: its result, where it ran (the workers and why), its wall
    time [s] and its store (``finish`` it once the files are written)."""

    result: object
    plan: WorkerPlan
    wall: float
    store: JobStore


def run_kept(
    run: Callable[[WorkerPlan, JobStore], object], out: pathlib.Path, key: dict, settings, resume: bool
) -> KeptRun | int:
    """A study run the one way: its store in ``out`` (its key: ``key`` and the ``settings`` that
    change its rows, i.e. all but the workers and the scheduler), timed, its interruptions handled.

    Args:
        run: the study, given the plan to tell and the store to keep its trajectories in.
        out: the results directory.
        key: what names the study (its kind and robot).
        settings: the study's settings dataclass (``trajectories``, ``scheduler`` among them).
        resume: ``--resume``: the trajectories the store kept are not run again.

    Returns:
        The finished run; or the exit code after a Ctrl-C, said in one line.

    Raises:
        UsageError: a resume that does not match, or ``--scheduler`` naming a scheduler that
        cannot be reached.
    """
    plan = WorkerPlan()
    key = key | {k: v for k, v in asdict(settings).items() if k not in ("workers", "scheduler")}
    store = open_store(out, key, resume)
    start = time.perf_counter()
    try:
        result = run(plan, store)
    except KeyboardInterrupt:
        return interrupted(store, settings.trajectories, out)
    except OSError as error:
        if settings.scheduler is None:
            raise
        raise UsageError(f"--scheduler {settings.scheduler}: {error}") from None
    return KeptRun(result, plan, time.perf_counter() - start, store)
