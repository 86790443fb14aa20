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
import signal
import sys
import time
import uuid
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from tqdm import tqdm

from nao_coop_dynamics.study.job_store import JobStore

_WORKER_TOKEN: dict[str, str] = {}  # per process: the study it is set up for


# An embedded cluster's start and close, each worker's own set-up aside [s]: on this 2-core
# machine a 20-trajectory NAO study took 8.1 s on 2 workers against 5.4 s on 1 (issue 24).
CLUSTER_START_S = 5.0


@dataclass
class WorkerPlan:
    """What :func:`run_jobs` chose, as its ``on_plan`` callback records it: the workers (1: this
    process; 0: an existing cluster) and why."""

    workers: int = 1
    why: str = ""

    def __call__(self, workers: int, why: str) -> None:
        self.workers, self.why = workers, why

    def words(self) -> str:
        where = "on an existing cluster" if self.workers == 0 else f"{self.workers} worker" + "s" * (self.workers > 1)
        return f"{where}; {self.why}" if self.why and self.why != "requested" else where


def default_workers() -> int:
    return os.cpu_count() or 1


def plan_workers(first_s: float, init_s: float, remaining: int, cores: int) -> tuple[int, str]:
    """How many workers should run the ``remaining`` jobs, from the first one's time here.

    Args:
        first_s: the first job's time in this process [s].
        init_s: the set-up's time (each new worker pays it again) [s].
        remaining: the jobs left.
        cores: the processes that may run them.

    Returns:
        (1: go on in this process, or the embedded cluster's workers; why, in words).
    """
    here = remaining * first_s
    workers = max(1, min(cores, remaining))
    there = CLUSTER_START_S + init_s + here / workers
    if workers > 1 and there < here:
        return workers, f"auto: {remaining} more jobs of {first_s:.2g} s, about {there:.0f} s on {workers} workers"
    return 1, f"auto: {remaining} more jobs of {first_s:.2g} s, about {here:.0f} s in this process"


def run_jobs(
    init: Callable[..., None],
    init_args: tuple,
    task: Callable[[Any], Any],
    jobs: Sequence,
    workers: int | None,
    scheduler: str | None = None,
    progress: bool = False,
    on_plan: Callable[[int, str], None] | None = None,
    store: JobStore | None = None,
    one_process: str = "",
) -> list:
    """``task(job)`` for every job, after ``init(*init_args)`` once in each process that runs some.

    Args:
        init, task: module-level functions (Dask sends them by reference).
        init_args: their set-up arguments (picklable; scattered once to every worker).
        jobs: one per trajectory.
        workers: <= 1 with no ``scheduler``: in this process; more: an embedded LocalCluster;
            None: chosen by the size of the job (:func:`plan_workers`, after the first job here).
        scheduler: the address of an existing Dask scheduler (tcp://HOST:PORT or tls://...).
        progress: a progress bar on stderr (tqdm).
        on_plan: told the workers that ran (1: this process; 0: an existing cluster) and why.
        store: where each finished job is kept as it finishes; the jobs it holds are not run again.
        one_process: when ``workers`` is None, why the jobs stay in this process whatever their
            size (jobs that a second worker slows: memory-bound ones); "" lets their size decide.

    Returns:
        The results, in the order of ``jobs``.
    """
    tell = on_plan or (lambda count, why: None)
    results: dict[int, Any] = store.done() if store is not None else {}
    results = {i: r for i, r in results.items() if i < len(jobs)}

    def finished(index: int, result: Any) -> None:
        results[index] = result
        if store is not None:
            store.save(index, result)
        bar.update()

    pending = [i for i in range(len(jobs)) if i not in results]
    bar = tqdm(
        total=len(jobs), initial=len(results), unit="trajectory", disable=not progress, file=sys.stderr,
        dynamic_ncols=True,
    )  # fmt: skip
    with bar:
        if pending and scheduler is not None:
            tell(0, f"the cluster at {scheduler}")
            _run_on_dask(init, init_args, task, jobs, pending, 0, scheduler, finished)
        elif pending and workers is not None and workers > 1:
            tell(workers, "requested")
            _run_on_dask(init, init_args, task, jobs, pending, workers, None, finished)
        elif pending:
            start = time.perf_counter()
            init(*init_args)
            init_s = time.perf_counter() - start
            if workers is None:
                start = time.perf_counter()
                finished(pending[0], task(jobs[pending[0]]))
                workers, why = plan_workers(time.perf_counter() - start, init_s, len(pending) - 1, default_workers())
                if one_process:
                    workers, why = 1, f"auto: in this process ({one_process})"
                tell(workers, why)
                pending = pending[1:]
                if workers > 1:
                    _run_on_dask(init, init_args, task, jobs, pending, workers, None, finished)
                    pending = []
            else:
                tell(1, "requested")
            for index in pending:
                finished(index, task(jobs[index]))
        else:
            tell(1, "every trajectory was done already")
    return [results[i] for i in range(len(jobs))]


def _run_on_worker(job: Any, context: tuple) -> Any:
    """A Dask task: set this worker process up once per study (``context``), then one job."""
    token, init, init_args, task = context
    if _WORKER_TOKEN.get("study") != token:
        init(*init_args)
        _WORKER_TOKEN["study"] = token
    return task(job)


def _run_on_dask(init, init_args, task, jobs, pending, workers: int, scheduler: str | None, finished) -> None:
    import dask
    from dask.distributed import Client, LocalCluster, as_completed

    if scheduler is not None:
        client, cluster = Client(scheduler), None
    else:
        # Dask's nanny sets MALLOC_TRIM_THRESHOLD_ in its workers, and an explicit threshold turns
        # off glibc's adaptive mmap threshold: every array above 128 kB is then a fresh mmap, paid
        # in page faults (a shared-motion study of Baxter: 17 s of system time in 20 trajectories,
        # slower on 2 workers than on 1). Unset, the workers allocate as this process does.
        # The workers start with SIGINT ignored (Python keeps an ignored SIGINT at start-up): a
        # Ctrl-C reaches this process alone, which stops the cluster, rather than every worker
        # printing its own KeyboardInterrupt.
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            with dask.config.set({"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None}):
                cluster = LocalCluster(
                    n_workers=workers,
                    threads_per_worker=1,
                    processes=True,
                    host="127.0.0.1",
                    dashboard_address=None,
                    silence_logs=logging.CRITICAL,  # a task's error reaches its future; closing logs none
                )
        finally:
            signal.signal(signal.SIGINT, previous)
        client = Client(cluster)
    try:
        context = client.scatter((uuid.uuid4().hex, init, init_args, task), broadcast=True)
        futures = client.map(_run_on_worker, [jobs[i] for i in pending], context=context, pure=False)
        position = {future.key: index for future, index in zip(futures, pending)}
        for future in as_completed(futures):
            finished(position[future.key], future.result())
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
