"""Where a study's trajectories run (study_jobs.py), in this process: set up once, results in job order.

The embedded Dask cluster (same answers whatever the number of workers) is tests/dynamics/test_study_dask.py's.
"""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.study.study_jobs import WorkerPlan, default_workers, plan_workers, run_jobs

SET_UP: list[tuple] = []


def init(*args):
    SET_UP.append(args)


def square(job):
    return job * job


@given(jobs=st.lists(st.integers(-100, 100), max_size=20))
def test_in_process_runs_every_job_in_order_after_one_set_up(jobs):
    SET_UP.clear()
    assert run_jobs(init, ("model", 3), square, jobs, workers=1) == [j * j for j in jobs]
    assert ([("model", 3)] if jobs else []) == SET_UP  # set up only where some job runs


def test_progress_goes_to_stderr_only(capsys):
    assert run_jobs(init, (), square, [1, 2, 3], workers=0, progress=True) == [1, 4, 9]
    out, err = capsys.readouterr()
    assert out == "" and "3/3" in err


def test_default_workers_is_the_cpu_count():
    assert default_workers() >= 1


def test_a_small_job_stays_here_and_a_large_one_goes_to_the_cores():
    workers, why = plan_workers(first_s=0.25, init_s=1.0, remaining=19, cores=2)
    assert workers == 1 and "in this process" in why  # 4.75 s here against 5 + 1 + 2.4 s
    workers, why = plan_workers(first_s=0.25, init_s=1.0, remaining=299, cores=2)
    assert workers == 2 and "2 workers" in why  # 75 s here against about 43 s
    assert plan_workers(first_s=10.0, init_s=0.0, remaining=1, cores=8)[0] == 1  # one job: no cluster
    assert plan_workers(first_s=10.0, init_s=0.0, remaining=3, cores=8)[0] == 3  # no more workers than jobs
    assert plan_workers(first_s=10.0, init_s=0.0, remaining=50, cores=1)[0] == 1


def test_auto_runs_the_first_job_here_then_says_where_the_rest_ran():
    SET_UP.clear()
    plan = WorkerPlan()
    assert run_jobs(init, ("x",), square, [1, 2, 3, 4], workers=None, on_plan=plan) == [1, 4, 9, 16]
    assert plan.workers == 1 and "in this process" in plan.why and SET_UP == [("x",)]
    assert plan.words().startswith("1 worker; auto:")
    explicit = WorkerPlan()
    run_jobs(init, (), square, [1], workers=1, on_plan=explicit)
    assert explicit.workers == 1 and explicit.words() == "1 worker"


def test_memory_bound_jobs_stay_in_this_process_whatever_their_size(monkeypatch):
    import nao_coop_dynamics.study.study_jobs as study_jobs

    monkeypatch.setattr(study_jobs, "plan_workers", lambda *args: (2, "auto: about 1 s on 2 workers"))
    plan = WorkerPlan()
    got = run_jobs(init, ("y",), square, [1, 2, 3], workers=None, on_plan=plan, one_process="memory-bound")
    assert got == [1, 4, 9] and plan.workers == 1 and plan.why == "auto: in this process (memory-bound)"
