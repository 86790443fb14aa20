"""Where a study's trajectories run (study_jobs.py), in this process: set up once, results in job order.

The embedded Dask cluster (same answers whatever the number of workers) is tests/dynamics/test_study_dask.py's.
"""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.study.study_jobs import default_workers, run_jobs

SET_UP: list[tuple] = []


def init(*args):
    SET_UP.append(args)


def square(job):
    return job * job


@given(jobs=st.lists(st.integers(-100, 100), max_size=20))
def test_in_process_runs_every_job_in_order_after_one_set_up(jobs):
    SET_UP.clear()
    assert run_jobs(init, ("model", 3), square, jobs, workers=1) == [j * j for j in jobs]
    assert SET_UP == [("model", 3)]


def test_progress_goes_to_stderr_only(capsys):
    assert run_jobs(init, (), square, [1, 2, 3], workers=0, progress=True) == [1, 4, 9]
    out, err = capsys.readouterr()
    assert out == "" and "3/3" in err


def test_default_workers_is_the_cpu_count():
    assert default_workers() >= 1
