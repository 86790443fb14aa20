"""cli/study_resume.py through the running command: Ctrl-C mid-study prints one line, keeps the
finished trajectories, and --resume gives the rows an uninterrupted study gives."""

from __future__ import annotations

import os
import signal
import subprocess
import sys

import pytest
from ros.harness import wait_for

from nao_coop_dynamics.study.job_store import PARTIAL

STUDY = [
    "--robot",
    "so101_pair",
    "study",
    "--mode",
    "per-scheme",
    "--trajectories",
    "12",
    "--seed",
    "5",
    "--samples",
    "120",
]


def nao_coop(*argv: str) -> subprocess.Popen:
    command = [sys.executable, "-m", "nao_coop_dynamics.cli.main", *argv]
    return subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def kept(out) -> int:
    return len(list((out / PARTIAL).glob("*.pkl"))) if (out / PARTIAL).is_dir() else 0


@pytest.mark.parametrize("workers", ["1", "2"])
def test_ctrl_c_keeps_the_finished_trajectories_and_resume_runs_the_rest(tmp_path, workers):
    out, whole = tmp_path / "interrupted", tmp_path / "whole"
    process = nao_coop(*STUDY, "--workers", workers, "--out", str(out))
    wait_for(lambda: kept(out) >= 2 or process.poll() is not None, 120, "two trajectories kept")
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    if process.returncode == 0:
        pytest.skip("the study finished before the interrupt: nothing to test")  # a very fast machine
    assert process.returncode == 130, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "study interrupted:" in lines[0] and "of 12 trajectories kept" in lines[0], err
    assert "--resume" in lines[0] and "Traceback" not in err
    before = kept(out)
    resumed = nao_coop(*STUDY, "--workers", "1", "--out", str(out), "--resume")
    resumed_out, resumed_err = resumed.communicate(timeout=300)
    assert resumed.returncode == 0, resumed_err
    assert not (out / PARTIAL).exists() and before >= 2
    fresh = nao_coop(*STUDY, "--workers", "1", "--out", str(whole))
    assert fresh.communicate(timeout=300)[0] and fresh.returncode == 0
    assert (out / "power_loss.csv").read_text() == (whole / "power_loss.csv").read_text()


def test_resume_with_nothing_interrupted_is_one_line(tmp_path):
    code = subprocess.run(
        [sys.executable, "-m", "nao_coop_dynamics.cli.main", *STUDY, "--out", str(tmp_path), "--resume"],
        capture_output=True,
        text=True,
        env=dict(os.environ),
    )
    assert code.returncode == 2 and code.stderr.strip().count("\n") == 0
    assert "--resume: no interrupted study in" in code.stderr


def test_run_kept_gives_the_result_the_exit_code_or_one_line(tmp_path, capsys):
    import dataclasses

    from nao_coop_dynamics.cli.study_resume import INTERRUPTED, run_kept
    from nao_coop_kinematics.cli.support import UsageError

    @dataclasses.dataclass(frozen=True)
    class Settings:
        trajectories: int = 3
        scheduler: str | None = None
        workers: int | None = None

    kept = run_kept(lambda plan, store: 41, tmp_path, {"study": "test"}, Settings(), False)
    assert kept.result == 41 and kept.wall >= 0.0 and kept.store is not None

    def ctrl_c(plan, store):
        raise KeyboardInterrupt

    assert run_kept(ctrl_c, tmp_path, {"study": "test"}, Settings(), True) == INTERRUPTED
    assert "0 of 3 trajectories kept" in capsys.readouterr().err

    def unreachable(plan, store):
        raise OSError("Timed out")

    with pytest.raises(UsageError, match="--scheduler tcp://x:1: Timed out"):
        run_kept(unreachable, tmp_path, {"study": "test"}, Settings(scheduler="tcp://x:1"), True)
    with pytest.raises(OSError):  # no scheduler named: not the user's input, a real failure
        run_kept(unreachable, tmp_path, {"study": "test"}, Settings(), True)
