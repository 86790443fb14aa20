"""The study on a Dask cluster gives the rows of the in-process run, whatever ran them."""

from __future__ import annotations

import logging

import numpy as np
import pytest

from nao_coop_dynamics.cli.main import main
from nao_coop_dynamics.study.redundant_study import RedundantStudySettings, run_redundant_study
from nao_coop_dynamics.study.study import StudySettings, run_study
from nao_coop_dynamics.study.study_config import load_study_config
from nao_coop_kinematics.model.config_io import load_table2
from nao_coop_kinematics.schemes import SchemeTable

distributed = pytest.importorskip("distributed")


def same_rows(a: list[dict], b: list[dict]) -> None:
    assert len(a) == len(b)
    for x, y in zip(a, b):
        assert x.keys() == y.keys()
        for key in x:
            if isinstance(x[key], float) and np.isnan(x[key]):
                assert np.isnan(y[key]), key
            else:
                assert x[key] == y[key], key


def two_worker_cluster():
    """An existing cluster of two worker processes on 127.0.0.1 (as a user would start one)."""
    return distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
        silence_logs=logging.ERROR,
    )


def test_an_existing_cluster_of_two_workers_gives_the_in_process_rows(config):
    table = SchemeTable(load_table2())
    study = load_study_config().with_overrides(samples=25)
    common = dict(trajectories=4, seed=11, schemes="admissible", samples=25, t_final=1.0)
    _, here = run_study(config, study, table, StudySettings(workers=1, **common))
    with two_worker_cluster() as cluster:
        _, there = run_study(
            config, study, table, StudySettings(workers=1, scheduler=cluster.scheduler_address, **common)
        )
        with distributed.Client(cluster) as client:
            ran_on = {w["id"] for w in client.scheduler_info()["workers"].values()}
    assert len(ran_on) == 2
    assert [r["trajectory"] for r in there] == sorted(r["trajectory"] for r in there)
    same_rows(there, here)


def test_the_redundant_study_on_a_cluster_gives_the_in_process_rows(config):
    study = load_study_config().with_overrides(samples=25)
    common = dict(trajectories=2, seed=3, actuated=5, samples=25, t_final=1.0, squeeze=2.0)
    _, here = run_redundant_study(config, study, RedundantStudySettings(workers=1, **common))
    with two_worker_cluster() as cluster:
        _, there = run_redundant_study(
            config, study, RedundantStudySettings(workers=1, scheduler=cluster.scheduler_address, **common)
        )
    assert len(here) > 100 and [r["trajectory"] for r in there] == sorted(r["trajectory"] for r in there)
    same_rows(there, here)


def test_a_bad_scheduler_address_is_a_usage_error(tmp_path, capsys):
    assert main(["study", "--trajectories", "1", "--scheduler", "localhost:8786", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "--scheduler" in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
