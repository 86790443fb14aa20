"""The CLI failures of issue 13, one test each: one line on stderr naming the argument or the
file and what was wrong, exit 2 for bad input, never a traceback."""

from __future__ import annotations

import re
import shutil

import pytest

from nao_coop_dynamics.cli.suite_params import SUITE_SCHEMAS, controller_parameters
from nao_coop_dynamics.model.suite import load_suite
from nao_coop_kinematics.model.robot_config import ConfigError
from nao_coop_kinematics.runtime.parameter_schema import load_schema, robot_quantities
from nao_coop_kinematics.runtime.params_file import node_parameters

from .cli_fixtures import REPO, SAMPLE_BAG, Q, failure_lines, make_fixtures, run_cli


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    return make_fixtures(tmp_path_factory.mktemp("cli_error_fixtures"))


def bad_input(argv, *fragments):
    code, out, err = run_cli([str(a) for a in argv])
    lines = failure_lines(err)
    assert code == 2 and len(lines) == 1 and "Traceback" not in err, (argv, code, err)
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    return lines[0]


@pytest.mark.parametrize(
    "argv",
    [
        ["schemes", "--seed", "-1"],
        ["study", "--seed", "-3", "--out", "x"],
        ["trajectory", "--scheme", "41", "--seed", "-1"],
    ],
)
def test_a_negative_seed_is_bad_input(argv):
    bad_input(argv, "--seed", "outside [0, 4294967295]")


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["analyze", "--scheme", "41", "--q", *Q[:9], "1e300"], "--q"),
        (["analyze", "--scheme", "41", "--q", *Q, "--grasp", *Q[:9], "nan"], "--grasp"),
        (["analyze", "--scheme", "41", "--q", *Q[:9], "inf"], "--q"),
        (["draw", "--q", *Q[:9], "-1e200", "--out", "x.png"], "--q"),
        (["trajectory", "--scheme", "41", "--seed", "1", "--t-final", "inf"], "--t-final"),
        (["trajectory", "--scheme", "41", "--seed", "1", "--t-final", "1e300"], "--t-final"),
        (["study", "--trajectories", "nan", "--out", "x"], "--trajectories"),
        (["study", "--workers", "1e9", "--out", "x"], "--workers"),
        (["schemes", "--samples", "1e9"], "--samples"),
    ],
)
def test_non_finite_and_absurd_numbers_stop_at_the_parser(argv, fragment):
    bad_input(argv, fragment)


def test_trajectory_samples_are_capped():
    line = bad_input(["trajectory", "--scheme", "41", "--seed", "1", "--samples", "100000000"], "--samples")
    assert "10000" in line


def test_draw_refuses_an_unknown_picture_format_and_a_directory(tmp_path):
    bad_input(["draw", "--q", *Q, "--out", tmp_path / "arms.bmp"], "unsupported picture format '.bmp'")
    bad_input(["draw", "--q", *Q, "--out", tmp_path], "is a directory")
    assert list(tmp_path.iterdir()) == [] and not tmp_path.with_suffix(".png").exists()


@pytest.mark.parametrize(
    "name, fragment",
    [
        ("params_robot", "not a ROS 2 parameters file"),
        ("params_text", "not a ROS 2 parameters file"),
        ("params_list", "not a ROS 2 parameters file"),
        ("params_no_ros_parameters", "ros__parameters"),
        ("params_negative_kp", "kp: -1 is outside [0, 100000]"),
        ("params_string_kd", "kd: expected a number, got 'fast'"),
        ("params_nan_mass", "object_mass"),
        ("params_short_grasp", "grasp_nao: expected 10 values, got 8"),
        ("params_grasp_strings", "grasp_nao: expected a number"),
        ("params_int_scheme", "initial_scheme: expected a string"),
        ("params_unknown_scheme", "initial_scheme"),
        ("params_huge_sides", "object_sides: 1e+300 is outside [0, 1]"),
        ("config_binary", "not a text file"),
    ],
)
def test_recompute_checks_its_parameters_file(files, name, fragment):
    line = bad_input(["bag", "recompute", SAMPLE_BAG, "--params-file", files[name]], fragment)
    assert str(files[name]) in line


def test_recompute_with_the_suite_parameters_agrees_with_the_recording():
    suite = REPO / "config" / "suite.yaml"
    code, out, err = run_cli(["bag", "recompute", str(SAMPLE_BAG), "--params-file", str(suite)])
    assert code == 0, err
    # Exactly 0 on the CPU that recorded the bag; numpy picks its SIMD kernels (sin, cos, ...) by
    # the CPU at run time, so another CPU may differ in the last bit (1.0e-15 N m on an AMD EPYC
    # without AVX-512, with the code of the recording too). A real change is orders larger.
    difference = float(re.search(r"largest difference (\S+) N m", out).group(1))
    assert difference <= 1e-13, out


def test_the_suite_parameters_are_the_nodes_values():
    values = controller_parameters(REPO / "config" / "suite.yaml", *load_suite())
    # NAO's scheme at start is the default (Table 2 no. 4): the file says nothing of it
    assert values.kp == 400.0 and values.kd == 40.0 and values.initial_scheme == "11100-00100"
    assert len(values.grasp_nao) == 10
    # the controller's own section overrides the shared one, as ROS applies them
    schema = load_schema(SUITE_SCHEMAS["controller"]).resolve(robot_quantities(load_suite()[0]))
    data = {"/**": {"ros__parameters": {"kp": 1.0}}, "/**/controller": {"ros__parameters": {"kp": 2.0}}}
    assert node_parameters(data, "x", schema).kp == 2.0
    with pytest.raises(ConfigError, match="x: /\\*\\*: kp: expected a number, got True"):
        node_parameters({"/**": {"ros__parameters": {"kp": True}}}, "x", schema)


@pytest.mark.parametrize("value", ["abc", "nan", "-1", "inf", ""])
def test_a_tolerance_that_is_not_a_number_fails(value):
    bad_input(["bag", "recompute", SAMPLE_BAG, "--tolerance", value], "--tolerance")


@pytest.mark.parametrize(
    "name, fragment",
    [
        ("config_truncated", ""),
        ("config_not_yaml", "not valid YAML"),
        ("config_list", ""),
        ("config_empty", ""),
        ("config_wrong_types", ""),
        ("config_nan_gravity", ""),
        ("config_scalar_for_mapping", ""),
        ("config_binary", "not a text file"),
        ("a_file", ""),
    ],
)
@pytest.mark.parametrize("command", [["summary"], ["analyze", "--scheme", "41", "--q", *Q], ["singularities"]])
def test_a_bad_robot_config_is_named(files, name, fragment, command):
    line = bad_input(["--config", files[name], *command], fragment)
    assert str(files[name]) in line


def test_a_missing_config_is_named():
    bad_input(["--config", "/nonexistent/robot.yaml", "summary"], "--config", "/nonexistent/robot.yaml", "no such file")
    bad_input(["--study-config", REPO / "config", "trajectory", "--scheme", "41", "--seed", "1"], "not a file")


@pytest.mark.parametrize("name", ["study_wrong_types", "config_truncated", "a_file"])
def test_a_bad_study_config_is_named(files, name):
    line = bad_input(["--study-config", files[name], "trajectory", "--scheme", "41", "--seed", "1"])
    assert str(files[name]) in line


@pytest.mark.parametrize(
    "kind",
    [
        "bag_cut",
        "bag_cut_with_metadata",
        "bag_head_only",
        "bag_garbage",
        "bag_bad_metadata",
        "bag_empty",
        "bag_two_mcaps",
        "a_file",
        "missing",
    ],
)
@pytest.mark.parametrize("action", ["verify", "info", "recompute"])
def test_a_truncated_or_garbage_bag_is_bad_input(files, tmp_path, kind, action):
    bag = tmp_path / "missing" if kind == "missing" else files[kind]
    line = bad_input(["bag", action, bag])
    assert str(bag) in line


@pytest.mark.parametrize(
    "kind, code",
    [
        ("bag_cut", 0),
        ("bag_cut_with_metadata", 0),
        ("bag_bad_metadata", 0),
        ("bag_head_only", 2),
        ("bag_garbage", 2),
        ("bag_empty", 2),
    ],
)
def test_repair_rebuilds_a_cut_bag_and_refuses_garbage(files, tmp_path, kind, code):
    bag = shutil.copytree(files[kind], tmp_path / kind)
    result, out, err = run_cli(["bag", "repair", str(bag)])
    assert result == code and "Traceback" not in err, err
    if code == 0:
        assert "rebuilt with" in out and run_cli(["bag", "verify", str(bag)])[0] == 0
    else:
        assert len(failure_lines(err)) == 1 and str(bag) in err


@pytest.fixture
def no_demo_run(monkeypatch):
    from nao_coop_dynamics.cli import demo

    def refuse(*args, **kwargs):
        raise AssertionError("the demo started")

    monkeypatch.setattr(demo, "run_demo", refuse)
    monkeypatch.setenv("NAO_COOP_ROOT", str(REPO))


def test_demo_refuses_a_used_bag_directory_at_once(no_demo_run):
    bad_input(["demo", "--out", SAMPLE_BAG], f"--out {SAMPLE_BAG}: exists and is not empty")


def test_demo_refuses_an_unwritable_path(no_demo_run, files):
    bad_input(["demo", "--out", files["a_file"] / "bag"], "cannot write to")
    bad_input(["demo", "--out", "/proc/nao_coop/bag"], "cannot write to /proc/nao_coop")
    bad_input(["demo", "--out", files["a_file"]], "exists and is not a directory")


def test_demo_outside_the_repository_says_where_to_run(monkeypatch, tmp_path):
    monkeypatch.setenv("NAO_COOP_ROOT", str(tmp_path))
    bad_input(["demo"], "run from the repository")


def test_a_closed_pipe_in_process_is_quiet():
    code, _, err = run_cli(["singularities", "--format", "json"], closed_pipe=True)
    assert code == 141 and err == ""


def test_angles_outside_nao_ranges_are_analysed_with_a_warning():
    q = ["0"] * 10  # MDH zero: RShoulderRoll at -pi/2, below NAO's -1.326
    code, out, err = run_cli(["analyze", "--scheme", "41", "--q", *q])
    warnings = [line for line in err.splitlines() if line.startswith("nao-coop: warning: --q: ")]
    assert code == 0 and "RShoulderRoll = -1.571 rad is outside NAO's range" in err and len(warnings) >= 1
    assert failure_lines(err) == []
