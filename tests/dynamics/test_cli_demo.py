"""``nao-coop demo`` (cli/demo.py) without running the suite: the bag directory refused at once
when the recorder would refuse it, the demo's length from the params files, a node's params
entry, the failure report's log tail, the summary's lines, and main's exit code and summary file
(the run itself: tests/ros/test_demo.py)."""

from __future__ import annotations

import json
import pathlib

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.cli import demo
from nao_coop_kinematics.cli.support import UsageError

REPO = pathlib.Path(__file__).resolve().parents[2]
SAMPLE = REPO / "bags" / "sample_lockstep"


def test_a_new_or_empty_bag_directory_is_taken_and_its_parent_made(tmp_path):
    demo.check_out(tmp_path / "a" / "b" / "bag")
    assert (tmp_path / "a" / "b").is_dir() and not (tmp_path / "a" / "b" / "bag").exists()
    assert list((tmp_path / "a" / "b").iterdir()) == []  # the write probe is gone
    (tmp_path / "empty").mkdir()
    demo.check_out(tmp_path / "empty")


def test_a_bag_directory_the_recorder_would_refuse_is_refused_at_once(tmp_path):
    with pytest.raises(UsageError, match="exists and is not empty"):
        demo.check_out(SAMPLE)
    (tmp_path / "file").write_text("")
    with pytest.raises(UsageError, match="exists and is not a directory"):
        demo.check_out(tmp_path / "file")
    with pytest.raises(UsageError, match=r"cannot write to .*file: "):
        demo.check_out(tmp_path / "file" / "bag")


def write(path: pathlib.Path, text: str) -> pathlib.Path:
    path.write_text(text)
    return path


def test_the_demo_s_length_from_the_params_files(tmp_path):
    assert demo.demo_trajectory_end([]) == 4 * 1.5  # the kinematics node's defaults
    suite = REPO / "config" / "suite.yaml"
    data = yaml.safe_load(suite.read_text())["/**/kinematics"]["ros__parameters"]
    assert demo.demo_trajectory_end([suite]) == data.get("demo_moves", 4) * data.get("demo_duration", 1.5)
    first = write(tmp_path / "a.yaml", "/**:\n  ros__parameters:\n    demo_moves: 2\n    demo_duration: 3.0\n")
    second = write(tmp_path / "b.yaml", "kinematics:\n  ros__parameters:\n    demo_duration: 0.5\n")
    assert demo.demo_trajectory_end([first]) == 6.0
    assert demo.demo_trajectory_end([first, second]) == 1.0  # the last one wins
    odd = write(tmp_path / "c.yaml", "/kinematics:\n  ros__parameters:\n    demo_moves: many\n")
    broken = write(tmp_path / "d.yaml", "/**: [unclosed\n")
    assert demo.demo_trajectory_end([first, odd, broken, tmp_path / "absent.yaml"]) == 6.0


# floats in plain notation (a YAML 1.1 reader takes "1e-06" for a string)
scalars = st.one_of(
    st.integers(-(10**6), 10**6),
    st.integers(-(10**9), 10**9).map(lambda n: n / 1000),
    st.booleans(),
    st.sampled_from(["exact", "lockstep"]),
)


@given(
    node=st.sampled_from(["controller", "sim_driver", "kinematics"]),
    values=st.dictionaries(
        st.text("abcdefghijklmnopqrstuvwxyz_", min_size=1, max_size=12).map(lambda k: "p" + k), scalars, max_size=5
    ),
)
def test_a_node_s_params_entry_reads_back_as_its_values(node, values):
    text = demo.node_yaml(node, {k: str(v).lower() if isinstance(v, bool) else v for k, v in values.items()})
    data = yaml.safe_load(text)
    assert list(data) == [f"/**/{node}"]
    assert (data[f"/**/{node}"]["ros__parameters"] or {}) == values


def test_the_log_tail_is_the_last_lines_indented(tmp_path):
    log = write(tmp_path / "node.log", "".join(f"line {k}\n" for k in range(30)))
    assert demo.log_tail(log, 3) == "    line 27\n    line 28\n    line 29"
    assert demo.log_tail(write(tmp_path / "empty.log", "\n")) == "    (empty log)"
    assert demo.log_tail(tmp_path / "absent.log") == "    (no log)"


def summary(ok: bool = True) -> dict:
    run = {
        "switches": [{"mask": "10100-10001", "announced_to_applied_ms": 10.0}],
        "joint_states": 800,
        "duration_s": 8.0,
        "loop_rate_hz": 100.0,
        "commands": 799,
        "answered_share": 0.99875,
        "on_time_share": 1.0,
        "latency_p50_ms": 0.5,
        "latency_p99_ms": 2.0,
        "tracking_error_max": 1e-3,
        "tracking_error_rms": 2e-4,
        "closure_residual_max": 1e-12,
        "passive_disagreement_max": 3e-6,
        "eta_by_scheme": {"11100-00100": 1.25, "10100-10001": 0.5},
    }
    return {
        "bag": "bags/demo_x",
        "lockstep": True,
        "engine": "exact",
        "simulated_s": 7.51,
        "switch": {"ok": ok, "message": "switched", "round_trip_ms": 12.0, "to": "10100-10001", "requested_at_s": 2.5},
        "run": run,
        "recorded": {"/joint_states": 800, "/reference": 750},
        "plot": "bags/demo_x.png",
    }


def test_the_summary_s_lines():
    lines = demo.format_summary(summary()).splitlines()
    assert lines[0] == "demo: bag bags/demo_x (exact engine, lock-step, 7.51 s of simulated time)"
    assert lines[1] == "  switch to 10100-10001 at 2.50 s: ok in 12 ms (service round trip) - switched"
    assert lines[2] == "  driver applied 10100-10001 10.0 ms after it was announced"
    assert "800 joint_states over 8.00 s = 100.0 Hz; 799 commands (99.88 % of the states answered)" in lines[3]
    assert lines[-2] == "  eta per scheme segment: 11100-00100 1.250 N^2 m^2 s, 10100-10001 0.500 N^2 m^2 s"
    assert lines[-1] == "  recorded: 1550 messages on 2 topics; plot bags/demo_x.png"
    refused = demo.format_summary(summary(ok=False))
    assert "REFUSED" in refused


@pytest.fixture
def runs(monkeypatch, tmp_path):
    """run_demo replaced: each run's arguments recorded, its summary (or its failure) as set."""
    record: dict = {"calls": [], "ok": True, "fail": None}

    def run_demo(root, **kwargs):
        record["calls"].append(kwargs)
        if record["fail"]:
            raise demo.NodeExited(record["fail"])
        out = kwargs["out"] or tmp_path / "bags" / "demo_now"
        out.parent.mkdir(parents=True, exist_ok=True)
        return summary(record["ok"]) | {"bag": str(out), "engine": kwargs["engine"]}

    monkeypatch.setattr(demo, "run_demo", run_demo)
    monkeypatch.setenv("NAO_COOP_ROOT", str(REPO))
    return record


def test_main_writes_the_summary_and_its_code_is_the_switch_s(runs, tmp_path, capsys):
    out = tmp_path / "bag"
    assert demo.main(out=str(out)) == 0
    assert runs["calls"] == [{"out": out, "lockstep": False, "engine": "mujoco", "scene": True, "compose": True}]
    assert json.loads((tmp_path / "bag_summary.json").read_text())["bag"] == str(out)
    assert capsys.readouterr().out.startswith(f"demo: bag {out}")
    runs["ok"] = False
    assert demo.main(out=str(tmp_path / "again")) == 1


def test_compare_runs_the_other_engine_in_lock_step_beside(runs, tmp_path, capsys):
    out = tmp_path / "bag"
    assert demo.main(out=str(out), engine="exact", compare=True) == 0
    assert [(c["engine"], c["lockstep"], c["out"]) for c in runs["calls"]] == [
        ("exact", False, out),
        ("mujoco", True, tmp_path / "bag_mujoco"),
    ]
    printed = capsys.readouterr().out
    assert "tracking by engine:" in printed and "  mujoco (lock-step): max 1.0 mrad" in printed


def test_a_node_that_exits_is_exit_1_and_one_report(runs, capsys):
    runs["fail"] = "the controller node exited (code 2); the last lines of x.log:\n    error: kp"
    assert demo.main() == 1
    out, err = capsys.readouterr()
    assert out == "" and err.startswith("nao-coop: demo stopped: the controller node exited (code 2)")


def test_outside_the_repository_nothing_starts(runs, monkeypatch, tmp_path):
    monkeypatch.setenv("NAO_COOP_ROOT", str(tmp_path))
    with pytest.raises(UsageError, match="run from the repository"):
        demo.main()
    assert runs["calls"] == []


def test_no_plot_for_a_run_without_joint_states(tmp_path):
    demo.plot_run([], tmp_path / "plot.png")
    assert not (tmp_path / "plot.png").exists()
