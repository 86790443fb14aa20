"""A generator over the whole ``nao-coop`` command line: random argument vectors for every
subcommand, good and bad options mixed (numbers nan/inf/negative/huge/not numbers, paths
missing/a directory/a file/not YAML/truncated, bags cut or garbage, parameters files of the
wrong kind), run in this process through ``nao_coop_dynamics.cli.main.main``.

Every case must end with an exit code of 0, 1 or 2 (141 when stdout is a closed pipe), no
traceback, and exactly one line on stderr for 1 and 2 (range warnings aside). Each case also
knows what it must give: 2 when it holds a bad value the command reads, 0 when all is good.

``NAO_COOP_FUZZ_EXAMPLES`` sets the number of cases (``make test``: 400, about 30 s; ``make fuzz``:
20000 by default).
Valid cases are kept cheap: tiny --samples, no study or trajectory that would start its work,
no demo that would start the node suite (a guard makes sure).
"""

from __future__ import annotations

import os
import pathlib
import shutil
import subprocess
import tempfile

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from .cli_fixtures import REPO, Q, failure_lines, make_fixtures, run_cli

EXAMPLES = int(os.environ.get("NAO_COOP_FUZZ_EXAMPLES", "400"))
COUNTED = {"cases": 0, "codes": {}}

# ---------------------------------------------------------------- the values
NOT_NUMBERS = ["nan", "NaN", "inf", "-inf", "1e309", "abc", "", "0x10", "1,5", "--"]


VALID = {"now": False}  # the case being drawn is a good one: every option good (set by cases())


@st.composite
def slot(draw, good: list, bad: list, omit: bool = True):
    """(argv fragment, bad) for one option: omitted, a good value or a bad one (never bad in a
    good case, unless the option has no good value)."""
    if VALID["now"] and (good or omit):
        bad = []
    choices = ([(None, False)] if omit else []) + [(g, False) for g in good] + [(b, True) for b in bad]
    return draw(st.sampled_from(choices))


def option(name: str, value) -> list[str]:
    if value is None:
        return []
    return [name, *value] if isinstance(value, list) else [name, value]


class Case:
    """An argument vector being built, with whether it holds a value the command reads that is bad."""

    def __init__(self):
        self.argv: list[str] = []
        self.bad = False

    def add(self, name: str, drawn: tuple) -> None:
        value, bad = drawn
        self.argv += option(name, value)
        self.bad |= bad


@st.composite
def global_options(draw, files, reads_config: bool, reads_study: bool) -> tuple[list[str], bool]:
    """--config, --inertia-source, --study-config: bad on parse (missing, a directory, binary) always
    counts; bad content counts only for a command that reads the file."""
    argv, bad = [], False
    pick = (
        (lambda options: draw(st.sampled_from([o for o in options if o is None or o[0] == "good"])))
        if VALID["now"]
        else (lambda options: draw(st.sampled_from(options)))
    )
    config = pick(
        [
            None,
            None,
            None,
            ("good", str(REPO / "config" / "nao_t14.yaml")),
            ("parse", "/nonexistent/robot.yaml"),
            ("parse", str(files["bag_empty"])),
            ("parse", str(files["config_binary"])),
        ]
        + [
            ("content", str(files[k]))
            for k in (
                "config_truncated",
                "config_not_yaml",
                "config_list",
                "config_empty",
                "config_wrong_types",
                "config_nan_gravity",
                "config_scalar_for_mapping",
                "a_file",
            )
        ]
    )
    if config:
        argv += ["--config", config[1]]
        bad |= config[0] == "parse" or (config[0] == "content" and reads_config)
    inertia = pick([None, None, ("good", "nao_urdf"), ("good", "paper_literal"), ("parse", "bogus"), ("parse", "")])
    if inertia:
        argv += ["--inertia-source", inertia[1]]
        bad |= inertia[0] == "parse"
    study = pick(
        [
            None,
            None,
            None,
            ("good", str(REPO / "config" / "study.yaml")),
            ("parse", "/nonexistent/study.yaml"),
            ("parse", str(files["config_binary"])),
            ("content", str(files["study_wrong_types"])),
            ("content", str(files["config_truncated"])),
            ("content", str(files["a_file"])),
        ]
    )
    if study:
        argv += ["--study-config", study[1]]
        bad |= study[0] == "parse" or (study[0] == "content" and reads_study)
    return argv, bad


ANGLES_GOOD = [Q, ["0"] * 10, ["3", "-3", "2", "1", "0", "0.5", "2", "-1", "-2", "1"], ["-99.5"] + ["0"] * 9]
ANGLES_BAD = [
    Q[:9],
    Q + ["0"],
    ["1"],
    Q[:9] + ["x"],
    Q[:9] + ["nan"],
    Q[:9] + ["inf"],
    Q[:9] + ["1e300"],
    Q[:9] + ["101"],
    Q[:9] + [""],
]
SCHEMES_GOOD = ["41", "4", "10100-10001", "RShoulderPitch,RElbowYaw,LShoulderRoll,LWristYaw", "1"]
SCHEMES_BAD = [
    "1111-00000",
    "11111-00000",
    "999",
    "0",
    "-4",
    "",
    "nope",
    "RShoulderPitch,Nope,LElbowYaw,LWristYaw",
    "41.5",
    "nan",
]


def pictures(files, tmp: pathlib.Path) -> tuple[list, list]:
    good = [str(tmp / "arms.png"), str(tmp / "arms.svg")]
    bad = [
        str(tmp / "arms.bmp"),
        str(tmp / "arms"),
        str(tmp),
        str(files["a_file"] / "x.png"),
        str(tmp / "missing" / "x.png"),
        "/proc/nao_coop.png",
        "",
    ]
    return good, bad


# ---------------------------------------------------------------- the commands
@st.composite
def summary_case(draw, files, tmp):
    case = Case()
    case.argv.append("summary")
    case.add("--format", draw(slot(["table", "json"], ["xml", "", "JSON"])))
    return case, {"config": True}


@st.composite
def schemes_case(draw, files, tmp):
    case = Case()
    case.argv.append("schemes")
    if draw(st.booleans()):
        case.argv.append("--distinct")
    case.add("--format", draw(slot(["table", "json", "csv"], ["yaml", ""])))
    # never omitted: the default (100 samples) is too slow for thousands of cases
    case.add(
        "--samples",
        draw(slot(["1", "2"], NOT_NUMBERS + ["0", "-1", "100001", "1e9", "2.5", "99999999999"], omit=False)),
    )
    case.add("--seed", draw(slot(["0", "7", "4294967295"], NOT_NUMBERS + ["-1", "4294967296", "1.5", "-99999"])))
    return case, {"config": True}


@st.composite
def robot_case(draw, files, tmp):
    """summary or schemes of a described robot (--robot): the description's name or file, good or bad."""
    case = Case()
    command = draw(st.sampled_from(["summary", "schemes"]))
    case.argv.append(command)
    robots = ["so101_pair", str(REPO / "config" / "robots" / "so101_pair.yaml")]
    bad_robots = ["no_such_robot", "", str(tmp), str(files["a_file"]), str(files["config_not_yaml"]), "x/y.yaml"]
    robot = draw(slot(robots, bad_robots, omit=False))
    case.add("--robot", robot)
    if command == "schemes":
        case.add("--samples", draw(slot(["1", "2"], NOT_NUMBERS + ["0", "-1"], omit=False)))
        case.add("--actuated", draw(slot(["4", "5", "10"], ["3", "11", "0", "17", "x", "nan"])))
        case.add("--format", draw(slot(["table", "json", "csv"], ["yaml"])))
        if draw(st.booleans()):
            # two SO-101s are each other's image: one scheme per image pair, of m = 4 motors only
            case.argv.append("--distinct")
            if "--actuated" in case.argv and case.argv[case.argv.index("--actuated") + 1] != "4":
                case.bad = True
    else:
        case.add("--format", draw(slot(["table", "json"], ["xml"])))
    return case, {"config": False, "described": True}


@st.composite
def configuration_case(draw, files, tmp, command: str):
    case = Case()
    case.argv.append(command)
    q = draw(slot(ANGLES_GOOD, ANGLES_BAD + [[]], omit=False))
    if q[0] == []:  # --q with no value
        case.argv.append("--q")
        case.bad = True
    else:
        case.add("--q", q)
    grasp = draw(st.sampled_from(["omit", "same"] + ([] if VALID["now"] else ["open", "short"])))
    if grasp == "same" and not q[1]:
        case.argv += ["--grasp", *q[0]]
    elif grasp == "open":  # a grasp the q does not close the loop for
        case.add("--grasp", (["0.3"] * 10, True))
    elif grasp == "short":
        case.add("--grasp", (["0"] * 3, True))
    case.add("--angles", draw(slot(["mdh", "nao"], ["deg", ""])))
    if command == "analyze":
        case.add("--scheme", draw(slot(SCHEMES_GOOD, SCHEMES_BAD)))
        if "--scheme" not in case.argv:
            case.bad = True  # required
        case.add("--format", draw(slot(["table", "json"], ["csv"])))
    else:
        good, bad = pictures(files, tmp)
        # a good picture takes 0.5-2 s to draw: only with another bad value (test_cli.py draws one)
        out = draw(slot(good, bad, omit=True))
        case.add("--out", out)
        if out[0] is None:
            case.bad = True  # required
        if not case.bad:
            case.argv += ["--out", bad[0]]
            case.bad = True
        case.add("--title", draw(slot(["", "arms at rest", "é ü"], [])))
    return case, {"config": True}


@st.composite
def singularities_case(draw, files, tmp):
    case = Case()
    case.argv.append("singularities")
    case.add("--format", draw(slot(["table", "json"], ["csv", "tabel"])))
    return case, {"config": True}


NUMBER_OPTIONS = {  # option: (good values, bad values) for study and trajectory
    "--trajectories": (["1", "300", "100000"], NOT_NUMBERS + ["0", "-3", "100001", "1.5", "1e12"]),
    "--seed": (["0", "3", "4294967295"], NOT_NUMBERS + ["-1", "-4", "4294967296", "2.5"]),
    "--samples": (["3", "50", "10000"], NOT_NUMBERS + ["2", "0", "-5", "10001", "100000000", "3.5"]),
    "--t-final": (["0.5", "1", "3600", "1e-3"], NOT_NUMBERS + ["0", "-1", "1e-9", "3601", "1e300"]),
    "--workers": (["1", "2"], NOT_NUMBERS + ["0", "-2", "257", "1.5"]),
}


@st.composite
def study_case(draw, files, tmp):
    """Never a good one: it would run the study (test_study.py runs small ones)."""
    case = Case()
    case.argv.append("study")
    for name in ("--trajectories", "--seed", "--samples", "--t-final", "--workers"):
        good, bad = NUMBER_OPTIONS[name]
        case.add(name, draw(slot(good, bad)))
    case.add("--schemes", draw(slot(["admissible", "paper64", "all"], ["some", ""])))
    out = draw(
        slot([str(tmp / "study")], [str(files["a_file"]), str(files["a_file"] / "sub"), "/proc/nao_coop/x"], omit=False)
    )
    case.add("--out", out)
    return case, {"config": True, "study": True, "must_fail": "--out"}


@st.composite
def trajectory_case(draw, files, tmp):
    """Never a good one: its census takes seconds (the pipe test below runs one)."""
    case = Case()
    case.argv.append("trajectory")
    case.add("--scheme", draw(slot(["41"], SCHEMES_BAD, omit=True)))
    if "--scheme" not in case.argv:
        case.bad = True
    seed = draw(slot(NUMBER_OPTIONS["--seed"][0], NUMBER_OPTIONS["--seed"][1]))
    case.add("--seed", seed)
    if seed[0] is None:
        case.bad = True  # required
    for name in ("--t-final", "--samples"):
        case.add(name, draw(slot(*NUMBER_OPTIONS[name])))
    case.add("--format", draw(slot(["json", "csv"], ["table", ""])))
    return case, {"config": True, "study": True, "must_fail": "--scheme"}


@st.composite
def demo_case(draw, files, tmp):
    """Only bad input: a good one starts the node suite (tests/ros/test_demo.py runs it)."""
    case = Case()
    case.argv.append("demo")
    if draw(st.booleans()):
        case.argv.append("--lockstep")
    layout = draw(st.sampled_from([[], ["--composed"], ["--separate"], ["--separate", "--composed"]]))
    case.argv += layout
    case.bad |= len(layout) == 2  # the two layouts exclude each other
    used = files["bag_small"]  # exists and is not empty
    case.add(
        "--out",
        draw(
            slot(
                [],
                [str(used), str(files["a_file"]), str(files["a_file"] / "bag"), "/proc/nao_coop/bag", ""],
                omit=False,
            )
        ),
    )
    case.add("--frequency", draw(slot([], ["10"])))
    cut = []  # the joints of the good --motor-fault values drawn: a motor is cut once
    for _ in range(draw(st.integers(0, 2))):
        value, bad = draw(slot(list(MOTOR_FAULTS_GOOD), MOTOR_FAULTS_BAD))
        case.add("--motor-fault", (value, bad or (value is not None and MOTOR_FAULTS_GOOD[value] in cut)))
        cut += [MOTOR_FAULTS_GOOD[value]] if value is not None and not bad else []
    return case, {}


MOTOR_FAULTS_GOOD = {"RShoulderPitch:2.5": "RShoulderPitch", "1:4": "RShoulderPitch", "LWristYaw:0": "LWristYaw"}
MOTOR_FAULTS_BAD = [
    "Nose:1",
    "0:1",
    "11:1",
    "RShoulderPitch",
    "RShoulderPitch:",
    "RShoulderPitch:1:0.5",
    "RShoulderPitch:abc",
    "RShoulderPitch:nan",
    "RShoulderPitch:1e309",
    "RShoulderPitch:-0.5",
    "RShoulderPitch:7.5",
    "RShoulderPitch:100",
    "",
]


BAG_EXPECTED = {  # bag fixture: (exit code of verify/info/recompute, of repair)
    "bag_small": (0, 0),
    "bag_cut": (2, 0),
    "bag_cut_with_metadata": (2, 0),
    "bag_head_only": (2, 2),
    "bag_garbage": (2, 2),
    "bag_bad_metadata": (2, 0),
    "bag_empty": (2, 2),
    "bag_two_mcaps": (2, 2),
}
PARAMS_BAD = [
    "params_robot",
    "params_text",
    "params_list",
    "params_no_ros_parameters",
    "params_negative_kp",
    "params_string_kd",
    "params_nan_mass",
    "params_short_grasp",
    "params_grasp_strings",
    "params_int_scheme",
    "params_unknown_scheme",
    "params_huge_sides",
]


@st.composite
def bag_case(draw, files, tmp):
    case = Case()
    valid = VALID["now"]
    action = draw(st.sampled_from(["verify", "info", "recompute", "repair"] + ([] if valid else ["fix", ""])))
    case.argv += ["bag", action]
    case.bad |= action in ("fix", "")
    kind = draw(
        st.sampled_from(
            [k for k, codes in BAG_EXPECTED.items() if not valid or codes[action == "repair"] == 0]
            + ([] if valid else ["missing", "a_file", "none"])
        )
    )
    if kind == "none":
        case.bad = True
    elif kind in ("missing", "a_file"):
        case.argv.append(str(tmp / "missing") if kind == "missing" else str(files["a_file"]))
        case.bad = True
    else:
        bag = files[kind]
        if action == "repair":  # it rewrites the bag: a copy of its own
            bag = pathlib.Path(shutil.copytree(bag, tmp / f"copy_{len(list(tmp.iterdir()))}"))
        case.argv.append(str(bag))
        expected = BAG_EXPECTED[kind][action == "repair"]
        case.bad |= expected == 2
    params = draw(
        st.sampled_from(
            [None, None, ("good", str(REPO / "config" / "suite.yaml"))]
            + (
                []
                if valid
                # a binary file fails on parse, for every action: the option's type reads it
                else [("parse", "/nonexistent.yaml"), ("parse", str(files["bag_empty"]))]
                + [("parse", str(files["config_binary"]))]
                + [("content", str(files[k])) for k in PARAMS_BAD]
            )
        )
    )
    if params:
        case.argv += ["--params-file", params[1]]
        case.bad |= params[0] == "parse" or (params[0] == "content" and action == "recompute")
    # not 0: on another CPU than the recording's, numpy's SIMD kernels change the last bit (1e-15 N m)
    case.add("--tolerance", draw(slot(["1e-9", "0.5", "1e-13"], NOT_NUMBERS + ["-1", "1e7", "1e-9x"])))
    return case, {}


@st.composite
def junk_case(draw, files, tmp):
    """No command, an unknown one, stray words and options, help."""
    case = Case()
    if VALID["now"]:
        case.argv += draw(st.sampled_from([["--help"], ["-h"], ["schemes", "--help"], ["bag", "-h"], ["study", "-h"]]))
        return case, {"help": True}
    words = draw(
        st.lists(
            st.sampled_from(
                [
                    "",
                    "x",
                    "--",
                    "-",
                    "--nope",
                    "-q",
                    "help",
                    "schemes2",
                    "--format",
                    "json",
                    "\x00",
                    "-h",
                    "--help",
                    "analyse",
                    "bag",
                ]
            ),
            max_size=4,
        )
    )
    case.argv += words
    helps = any(w in ("-h", "--help") for w in words)
    case.bad = not helps
    return case, {"help": helps}


COMMANDS = {
    "summary": summary_case,
    "schemes": schemes_case,
    "analyze": None,
    "draw": None,
    "singularities": singularities_case,
    "study": study_case,
    "trajectory": trajectory_case,
    "demo": demo_case,
    "bag": bag_case,
    "junk": junk_case,
    "robot": robot_case,
}


@st.composite
def cases(draw, files, tmp):
    name = draw(st.sampled_from(list(COMMANDS)))
    # a third good (schemes: a sixth, it costs 0.3 s); study, trajectory, draw, demo get a bad value anyway
    VALID["now"] = draw(st.sampled_from([True, False, False] + ([False] * 3 if name == "schemes" else [])))
    if name in ("analyze", "draw"):
        case, reads = draw(configuration_case(files, tmp, name))
    else:
        case, reads = draw(COMMANDS[name](files, tmp))
    if name != "junk":
        argv, bad = draw(global_options(files, reads.get("config", False), reads.get("study", False)))
        case.argv[:0] = argv
        case.bad |= bad
        if reads.get("described") and ("--config" in argv or "--inertia-source" in argv):
            case.bad = True  # the paper model's options with a described robot: refused
    if reads.get("must_fail") and not case.bad:  # study, trajectory: a good case would start the work
        case.argv += [
            reads["must_fail"],
            SCHEMES_BAD[0] if reads["must_fail"] == "--scheme" else str(files["a_file"] / "sub"),
        ]
        case.bad = True
    closed_pipe = draw(st.sampled_from([False, False, False, True]))
    return name, case, reads.get("help", False), closed_pipe


# ---------------------------------------------------------------- the property
@pytest.fixture(scope="module")
def files(tmp_path_factory):
    return make_fixtures(tmp_path_factory.mktemp("cli_fixtures"))


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("cli_work")


@pytest.fixture(autouse=True, scope="module")
def no_demo_run():
    """A generated demo case must never start the node suite."""
    from nao_coop_dynamics.cli import demo

    def refuse(*args, **kwargs):
        raise AssertionError("a generated case started the demo")

    real, demo.run_demo = demo.run_demo, refuse
    yield
    demo.run_demo = real


def check(name: str, case: Case, helps: bool, closed_pipe: bool) -> int:
    code, out, err = run_cli(case.argv, closed_pipe=closed_pipe)
    shown = f"nao-coop {' '.join(map(repr, case.argv))} -> {code}\nstderr: {err}"
    assert "Traceback" not in err and "Traceback" not in out, shown
    assert "internal error" not in err, shown  # a failure of ours, not of the input
    if closed_pipe and code == 141:
        assert err.strip() == "" or not failure_lines(err), shown  # quiet
        return code
    assert code in (0, 1, 2), shown
    if code in (1, 2):
        lines = failure_lines(err)
        assert len(lines) == 1 and lines[0].startswith("nao-coop: "), shown
    if helps and not closed_pipe:
        assert code in (0, 2), shown
    elif case.bad:
        assert code == 2, shown
    elif not helps:
        assert code == 0 or (closed_pipe and code == 141), shown
    return code


def test_generated_command_lines(files, work):
    @settings(
        max_examples=EXAMPLES,
        deadline=None,
        derandomize=False,
        database=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much],
    )
    @given(data=st.data())
    def property_(data):
        tmp = pathlib.Path(tempfile.mkdtemp(dir=work))
        try:
            name, case, helps, closed_pipe = data.draw(cases(files, tmp))
            code = check(name, case, helps, closed_pipe)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
        COUNTED["cases"] += 1
        COUNTED["codes"][code] = COUNTED["codes"].get(code, 0) + 1

    property_()
    print(f"\ngenerated command lines: {COUNTED['cases']} cases, exit codes {dict(sorted(COUNTED['codes'].items()))}")
    assert COUNTED["cases"] >= min(EXAMPLES, 2000) * 0.9  # hypothesis ran about as many as asked
    assert {0, 2} <= set(COUNTED["codes"])
    # the fixtures are as made: no case repaired a bag in place
    assert not (files["bag_cut"] / "metadata.yaml").exists()


# ---------------------------------------------------------------- pipes and the environment, in processes
def shell(command: str, **env) -> subprocess.CompletedProcess:
    return subprocess.run(
        ["bash", "-o", "pipefail", "-c", command],
        capture_output=True,
        text=True,
        cwd=REPO,
        env={**os.environ, **env},
        timeout=300,
    )


@pytest.mark.parametrize(
    "command",
    [
        "nao-coop schemes --format json --samples 3 | head -1",
        "nao-coop schemes --distinct --samples 3 | head -c 10",
        "nao-coop trajectory --scheme 41 --seed 3 --samples 50 --format json | head -c 1500",
        "nao-coop summary --format json | head -2",
    ],
)
def test_a_closed_pipe_is_quiet(command):
    result = shell(command)
    assert result.returncode in (0, 141), result
    assert result.stderr == "", result.stderr


@pytest.mark.parametrize(
    "command, code, fragment",
    [
        ("nao-coop summary > /dev/full", 1, "No space left on device"),
        ("nao-coop summary >&-", 1, "nao-coop: "),
        ("NAO_COOP_CONFIG=/nonexistent nao-coop summary", 2, "/nonexistent/nao_t14.yaml"),
        ("nao-coop study --trajectories 1 --out /proc/nao_coop_study", 2, "cannot write to /proc/nao_coop_study"),
    ],
)
def test_environment_failures_are_one_line(command, code, fragment):
    result = shell(command)
    assert result.returncode == code, result
    assert fragment in result.stderr and len(result.stderr.strip().splitlines()) == 1, result.stderr
    assert "Traceback" not in result.stderr


def test_debug_shows_the_traceback():
    result = shell("nao-coop --debug analyze --scheme 999 --q " + " ".join(Q))
    assert result.returncode != 0 and "Traceback" in result.stderr and "999" in result.stderr
