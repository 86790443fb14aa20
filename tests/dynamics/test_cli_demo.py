"""``nao-coop demo`` (cli/demo.py) without running the suite: the bag directory refused at once
when the recorder would refuse it, the demo's length from the params files, a node's params
entry, ``--motor-fault`` (read, refused, passed to the driver), the failure report's log tail,
the summary's lines (the faults' among them), and main's exit code and summary file (the run
itself: tests/ros/test_demo.py, with faults tests/ros/test_demo_faults.py)."""

from __future__ import annotations

import json
import pathlib

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from nao_coop_dynamics.bags.faults import InjectedFault
from nao_coop_dynamics.cli import demo
from nao_coop_kinematics.cli.support import UsageError
from nao_coop_kinematics.model.config_io import load_robot_config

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
        out.mkdir(parents=True, exist_ok=True)
        return summary(record["ok"]) | {"out": str(out), "bag": str(out / "bag"), "engine": kwargs["engine"]}

    monkeypatch.setattr(demo, "run_demo", run_demo)
    monkeypatch.setenv("NAO_COOP_ROOT", str(REPO))
    return record


def test_main_writes_the_summary_and_its_code_is_the_switch_s(runs, tmp_path, capsys):
    out = tmp_path / "run"
    assert demo.main(out=str(out)) == 0
    assert runs["calls"] == [
        {
            "switch_to": "41",
            "out": out,
            "lockstep": False,
            "engine": "mujoco",
            "scene": True,
            "compose": True,
            "faults": [],
            "robot": "",
        }
    ]
    assert json.loads((out / "summary.json").read_text())["bag"] == str(out / "bag")
    assert capsys.readouterr().out.startswith(f"demo: bag {out / 'bag'}")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]  # nothing beside it
    runs["ok"] = False
    assert demo.main(out=str(tmp_path / "again")) == 1


def test_compare_runs_the_other_engine_in_lock_step_inside_the_run(runs, tmp_path, capsys):
    out = tmp_path / "run"
    assert demo.main(out=str(out), engine="exact", compare=True) == 0
    assert [(c["engine"], c["lockstep"], c["out"]) for c in runs["calls"]] == [
        ("exact", False, out),
        ("mujoco", True, out / "mujoco"),
    ]
    assert (out / "mujoco" / "summary.json").exists() and sorted(p.name for p in tmp_path.iterdir()) == ["run"]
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


# ---------------------------------------------------------------- --motor-fault
JOINTS = load_robot_config().joint_names
END = 7.5  # the run's end [s]


@pytest.mark.parametrize(
    "text, joint, t",
    [
        ("RShoulderPitch:2.5", "RShoulderPitch", 2.5),
        ("3:1", "RElbowYaw", 1.0),  # a 1-based joint number
        ("10:0", "LWristYaw", 0.0),
        ("LElbowYaw:7.49", "LElbowYaw", 7.49),
        ("1:1e-3", "RShoulderPitch", 1e-3),
    ],
)
def test_a_motor_fault_names_its_joint_and_time(text, joint, t):
    assert demo.parse_motor_fault(text, JOINTS, END) == InjectedFault(joint, t)


@pytest.mark.parametrize(
    "text, reason",
    [
        ("Elbow:1", "unknown joint 'Elbow'"),
        ("rshoulderpitch:1", "unknown joint"),  # names as in JointState, exactly
        ("0:1", "unknown joint '0'"),
        ("11:1", "unknown joint '11'"),
        ("\u00b2:1", "unknown joint '\u00b2'"),  # a digit to isdigit(), but not one int() reads
        (":1", "unknown joint ''"),
        ("RShoulderPitch:abc", "must be numbers"),
        ("RShoulderPitch:", "must be numbers"),
        ("RShoulderPitch", "expected JOINT:T"),
        ("RShoulderPitch:1:0.5", "the demo cuts a motor, JOINT:T (no PEAK)"),
        ("RShoulderPitch:1:0.5:2", "expected JOINT:T"),
        ("RShoulderPitch:-0.5", "at least 0 s"),
        ("RShoulderPitch:nan", "at least 0 s"),
        ("RShoulderPitch:inf", "at least 0 s"),
        ("RShoulderPitch:7.5", "before the run's end, 7.5 s"),
        ("RShoulderPitch:100", "before the run's end"),
    ],
)
def test_a_bad_motor_fault_is_one_line_naming_it(text, reason):
    with pytest.raises(UsageError) as error:
        demo.parse_motor_fault(text, JOINTS, END)
    message = str(error.value)
    assert reason in message and message.startswith(f"--motor-fault {text!r}") and "\n" not in message


def test_a_motor_is_cut_once():
    assert demo.motor_faults(["1:1", "LWristYaw:2"], JOINTS, END) == [
        InjectedFault("RShoulderPitch", 1.0),
        InjectedFault("LWristYaw", 2.0),
    ]
    with pytest.raises(UsageError, match="RShoulderPitch given more than once"):
        demo.motor_faults(["1:1", "RShoulderPitch:2"], JOINTS, END)


@given(joint=st.integers(0, len(JOINTS) - 1), by_number=st.booleans(), t=st.floats(0.0, END, exclude_max=True))
def test_the_driver_reads_back_the_faults_given(joint, by_number, t):
    """What the CLI reads, the driver's params file says again: the joint by name, the time exactly."""
    fault = demo.parse_motor_fault(f"{joint + 1 if by_number else JOINTS[joint]}:{t!r}", JOINTS, END)
    assert fault == InjectedFault(JOINTS[joint], t)
    data = yaml.safe_load(demo.node_yaml("sim_driver", {"motor_faults": demo.fault_parameter([fault])}))
    (given,) = data["/**/sim_driver"]["ros__parameters"]["motor_faults"]
    assert demo.parse_motor_fault(given, JOINTS, END) == fault


def test_main_refuses_a_bad_fault_before_anything_starts(runs):
    with pytest.raises(UsageError, match="unknown joint 'Nose'"):
        demo.main(motor_fault=["Nose:1"])
    with pytest.raises(UsageError, match="before the run's end, 7.5 s"):  # config/suite.yaml's demo: 4 x 1.5 s + 1.5 s
        demo.main(motor_fault=["1:8"])
    assert runs["calls"] == []


def test_main_passes_the_faults_and_a_refused_switch_is_no_failure_then(runs, tmp_path):
    runs["ok"] = False  # a lost motor may rule the scheduled switch's scheme out
    assert demo.main(out=str(tmp_path / "bag"), motor_fault=["2:1.5"], compare=True) == 0
    assert [c["faults"] for c in runs["calls"]] == [[InjectedFault("RShoulderRoll", 1.5)]] * 2  # both engines


def fault(**changes) -> dict:
    record = {
        "joint": "RShoulderRoll",
        "t": 1.0,
        "actuated": True,
        "detected_after_s": 0.03,
        "switched_to": "10100-10001",
        "switched_after_s": 0.04,
        "recovered_after_s": 0.25,
        "recovery_threshold": 5e-3,
        "fatal": False,
    }
    return record | changes


@pytest.mark.parametrize(
    "record, line",
    [
        (
            fault(),
            "  motor fault: RShoulderRoll cut at 1.00 s: detected after 30 ms, switched to 10100-10001 after 40 ms, "
            "tracking back under 5.0 mrad after 250 ms",
        ),
        (
            fault(detected_after_s=None, switched_to=None, switched_after_s=None, recovered_after_s=None),
            "  motor fault: RShoulderRoll cut at 1.00 s: not detected, no switch, tracking never back under 5.0 mrad",
        ),
        (
            fault(actuated=False, detected_after_s=None, switched_to=None, switched_after_s=None),
            "  motor fault: RShoulderRoll cut at 1.00 s: passive then, no torque lost; not detected",
        ),
        (
            fault(fatal=True, switched_to=None, switched_after_s=None, recovered_after_s=None),
            "  motor fault: RShoulderRoll cut at 1.00 s: FATAL, no admissible scheme avoids the joints lost "
            "(holding what it can); detected after 30 ms",
        ),
    ],
)
def test_a_fault_s_line(record, line):
    assert demo.fault_line(record) == line


def test_the_faults_follow_the_switches_in_the_summary():
    lines = demo.format_summary(summary() | {"faults": [fault(), fault(joint="LWristYaw", t=5.0)]}).splitlines()
    assert lines[2].startswith("  driver applied")
    assert lines[3].startswith("  motor fault: RShoulderRoll") and lines[4].startswith("  motor fault: LWristYaw")
    assert "motor fault" not in demo.format_summary(summary())


def test_the_command_line_s_motor_faults_reach_the_run(runs, tmp_path, capsys):
    from nao_coop_dynamics.cli.main import main as cli

    out = str(tmp_path / "bag")
    assert cli(["demo", "--out", out, "--motor-fault", "1:1", "--motor-fault", "LWristYaw:2.5"]) == 0
    assert runs["calls"][0]["faults"] == [InjectedFault("RShoulderPitch", 1.0), InjectedFault("LWristYaw", 2.5)]
    capsys.readouterr()
    assert cli(["demo", "--motor-fault", "Nose:1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("nao-coop: --motor-fault 'Nose:1': unknown joint 'Nose'")
    assert len(runs["calls"]) == 1
