"""Where a study's trajectories run: in this process, on an embedded Dask cluster or on an
existing one. Shared by the 4-motor study (:mod:`study`) and the redundant one
(:mod:`redundant_study`).

Each job is one trajectory; a worker process sets itself up once per study (``init``, e.g.
building the model), then runs its jobs (``task``). The embedded ``LocalCluster`` listens on
127.0.0.1 only: a Dask worker runs whatever code its scheduler sends, so an existing cluster
(``scheduler``) is the user's explicit choice (docs/study.md: TLS). Results come back in job
order whatever ran them.
"""

from __future__ import annotations

import logging
import os
import sys
import uuid
from collections.abc import Callable, Sequence
from typing import Any

from tqdm import tqdm

_WORKER_TOKEN: dict[str, str] = {}  # per process: the study it is set up for


def default_workers() -> int:
    return os.cpu_count() or 1


def run_jobs(
    init: Callable[..., None],
    init_args: tuple,
    task: Callable[[Any], Any],
    jobs: Sequence,
    workers: int,
    scheduler: str | None = None,
    progress: bool = False,
) -> list:
    """``task(job)`` for every job, after ``init(*init_args)`` once in each process that runs some.

    Args:
        init, task: module-level functions (Dask sends them by reference).
        init_args: their set-up arguments (picklable; scattered once to every worker).
        jobs: one per trajectory.
        workers: <= 1 with no ``scheduler``: in this process; more: an embedded LocalCluster.
        scheduler: the address of an existing Dask scheduler (tcp://HOST:PORT or tls://...).
        progress: a progress bar on stderr (tqdm).

    Returns:
        The results, in the order of ``jobs``.
    """
    bar = tqdm(total=len(jobs), unit="trajectory", disable=not progress, file=sys.stderr, dynamic_ncols=True)
    with bar:
        if scheduler is None and workers <= 1:
            init(*init_args)
            results = []
            for job in jobs:
                results.append(task(job))
                bar.update()
            return results
        return _run_on_dask(init, init_args, task, jobs, workers, scheduler, bar)


def _run_on_worker(job: Any, context: tuple) -> Any:
    """A Dask task: set this worker process up once per study (``context``), then one job."""
    token, init, init_args, task = context
    if _WORKER_TOKEN.get("study") != token:
        init(*init_args)
        _WORKER_TOKEN["study"] = token
    return task(job)


def _run_on_dask(init, init_args, task, jobs, workers: int, scheduler: str | None, bar: tqdm) -> list:
    import dask
    from dask.distributed import Client, LocalCluster, as_completed

    if scheduler is not None:
        client, cluster = Client(scheduler), None
    else:
        # Dask's nanny sets MALLOC_TRIM_THRESHOLD_ in its workers, and an explicit threshold turns
        # off glibc's adaptive mmap threshold: every array above 128 kB is then a fresh mmap, paid
        # in page faults (a shared-motion study of Baxter: 17 s of system time in 20 trajectories,
        # slower on 2 workers than on 1). Unset, the workers allocate as this process does.
        with dask.config.set({"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None}):
            cluster = LocalCluster(
                n_workers=workers,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address=None,
                silence_logs=logging.ERROR,
            )
        client = Client(cluster)
    try:
        context = client.scatter((uuid.uuid4().hex, init, init_args, task), broadcast=True)
        futures = client.map(_run_on_worker, jobs, context=context, pure=False)
        position = {future.key: i for i, future in enumerate(futures)}
        results: list = [None] * len(jobs)
        for future in as_completed(futures):
            results[position[future.key]] = future.result()
            bar.update()
        return results
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
