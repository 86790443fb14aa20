"""study/job_store.py: finished trajectories survive as whole files; a resume must ask what the
stored study asked; a fresh study starts empty; finishing removes the store."""

from __future__ import annotations

import pytest

from nao_coop_dynamics.study.job_store import PARTIAL, JobStore, StoreError

SETTINGS = {"study": "pair", "seed": 3, "trajectories": 10, "samples": None}


def test_finished_jobs_come_back_by_index(tmp_path):
    store = JobStore(tmp_path, SETTINGS, resume=False)
    store.save(4, [{"eta": 1.5}])
    store.save(0, "zero")
    (tmp_path / PARTIAL / "7.tmp").write_bytes(b"half a pickle")  # a write cut short: ignored
    again = JobStore(tmp_path, dict(SETTINGS), resume=True)
    assert again.done() == {0: "zero", 4: [{"eta": 1.5}]}
    again.finish()
    assert not (tmp_path / PARTIAL).exists()


def test_a_resume_of_another_study_is_refused_naming_what_differs(tmp_path):
    JobStore(tmp_path, SETTINGS, resume=False).save(1, "x")
    with pytest.raises(StoreError, match="run with other seed, trajectories"):
        JobStore(tmp_path, SETTINGS | {"seed": 4, "trajectories": 11}, resume=True)


def test_nothing_to_resume_is_said(tmp_path):
    with pytest.raises(StoreError, match="no interrupted study in"):
        JobStore(tmp_path, SETTINGS, resume=True)


def test_a_fresh_study_forgets_the_last_one(tmp_path):
    JobStore(tmp_path, SETTINGS, resume=False).save(2, "old")
    assert JobStore(tmp_path, SETTINGS, resume=False).done() == {}
