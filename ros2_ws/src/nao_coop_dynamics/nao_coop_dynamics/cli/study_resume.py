"""``nao-coop study``'s interruptions: the finished trajectories kept (study/job_store.py), one
line on Ctrl-C saying what was kept, and ``--resume`` to run only the rest."""

from __future__ import annotations

import pathlib
import sys
from collections.abc import Callable
from typing import TypeVar

from nao_coop_dynamics.study.job_store import PARTIAL, JobStore, StoreError
from nao_coop_kinematics.cli.support import UsageError

INTERRUPTED = 130  # the shell's code for a Ctrl-C
T = TypeVar("T")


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


def run_kept(
    run: Callable[[], T], store: JobStore, total: int, out: pathlib.Path, scheduler: str | None
) -> tuple[T | None, int | None]:
    """``run()``, the study, with its interruptions handled the one way.

    Returns:
        (its result, None); or (None, the exit code) after a Ctrl-C, said in one line.

    Raises:
        UsageError: ``--scheduler`` names a scheduler that cannot be reached.
    """
    try:
        return run(), None
    except KeyboardInterrupt:
        return None, interrupted(store, total, out)
    except OSError as error:
        if scheduler is None:
            raise
        raise UsageError(f"--scheduler {scheduler}: {error}") from None
