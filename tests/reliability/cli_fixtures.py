"""Small files for the CLI tests: configs, parameters files and bags, good and bad, in a
temporary directory. Every bag is cut from the committed ``bags/sample_lockstep``."""

from __future__ import annotations

import contextlib
import io
import pathlib
import shutil
import sys

REPO = pathlib.Path(__file__).resolve().parents[2]
SAMPLE_BAG = REPO / "bags" / "sample_lockstep"
Q = ["0.1", "0.5", "0.2", "0.8", "0", "0.1", "2.5", "-0.2", "-0.8", "0"]


class ClosedPipe(io.StringIO):
    """A stdout whose reader has left: the first write raises BrokenPipeError."""

    def write(self, text: str) -> int:
        raise BrokenPipeError(32, "Broken pipe")


def run_cli(argv: list[str], closed_pipe: bool = False) -> tuple[int, str, str]:
    """``nao-coop argv`` in this process: (exit code, stdout, stderr)."""
    from nao_coop_dynamics.cli.main import main

    out, err = (ClosedPipe() if closed_pipe else io.StringIO()), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, ("" if closed_pipe else out.getvalue()), err.getvalue()


def failure_lines(err: str) -> list[str]:
    """stderr without the range warnings, which may precede the failure's one line."""
    return [line for line in err.splitlines() if line.strip() and not line.startswith("nao-coop: warning:")]


def _cut_bag(directory: pathlib.Path, size: int, metadata: bool) -> pathlib.Path:
    directory.mkdir()
    data = (SAMPLE_BAG / "sample_lockstep_0.mcap").read_bytes()
    (directory / f"{directory.name}_0.mcap").write_bytes(data[:size])
    if metadata:
        shutil.copy(SAMPLE_BAG / "metadata.yaml", directory / "metadata.yaml")
    return directory


def make_fixtures(root: pathlib.Path) -> dict[str, pathlib.Path]:
    """Named paths: ``bag_*`` bags, ``config_*`` robot YAMLs, ``params_*`` parameters files."""
    from nao_coop_dynamics.bags.repair import repair

    root.mkdir(parents=True, exist_ok=True)
    robot = (REPO / "config" / "nao_t14.yaml").read_text()
    suite = (REPO / "config" / "suite.yaml").read_text()
    files: dict[str, pathlib.Path] = {}

    def write(name: str, content: str | bytes) -> None:
        path = root / name
        path.write_bytes(content) if isinstance(content, bytes) else path.write_text(content)
        files[name.split(".")[0]] = path

    # a small good bag: the first 200 kB of the sample, repaired (summary and metadata rebuilt)
    files["bag_small"] = _cut_bag(root / "bag_small", 200_000, metadata=False)
    repair(files["bag_small"])
    files["bag_cut"] = _cut_bag(root / "bag_cut", 50_000, metadata=False)  # a killed recorder's
    files["bag_cut_with_metadata"] = _cut_bag(root / "bag_cut_with_metadata", 50_000, metadata=True)
    files["bag_head_only"] = _cut_bag(root / "bag_head_only", 20, metadata=True)  # cut inside the header
    garbage = root / "bag_garbage"
    garbage.mkdir()
    (garbage / "bag_garbage_0.mcap").write_bytes(bytes(range(256)) * 64)
    shutil.copy(SAMPLE_BAG / "metadata.yaml", garbage / "metadata.yaml")
    files["bag_garbage"] = garbage
    bad_metadata = shutil.copytree(files["bag_small"], root / "bag_bad_metadata")
    (bad_metadata / "metadata.yaml").write_text("rosbag2_bagfile_information: [unclosed\n")
    files["bag_bad_metadata"] = bad_metadata
    files["bag_empty"] = root / "bag_empty"
    files["bag_empty"].mkdir()
    files["bag_two_mcaps"] = shutil.copytree(files["bag_small"], root / "bag_two_mcaps")
    shutil.copy(files["bag_small"] / "bag_small_0.mcap", files["bag_two_mcaps"] / "other_0.mcap")

    write("config_truncated.yaml", robot[: len(robot) // 2])
    write("config_not_yaml.yaml", "joints: [1, 2\n  : : :\n")
    write("config_list.yaml", "[1, 2, 3]\n")
    write("config_empty.yaml", "")
    write("config_binary.yaml", b"\x89PNG\r\n\x1a\n\xff\xfe\x00\x01")
    write("config_wrong_types.yaml", robot.replace("gravity: [0.0, 0.0, -9.81]", "gravity: [0.0, zero, -9.81]"))
    write("config_nan_gravity.yaml", robot.replace("gravity: [0.0, 0.0, -9.81]", "gravity: [0.0, 0.0, .nan]"))
    write("config_scalar_for_mapping.yaml", "schema_version: 1\nmdh: 3\n")
    write("study_wrong_types.yaml", "schema_version: 1\nobject: 3\ntrajectory: {samples: many}\n")

    write("params_robot.yaml", robot)  # a YAML, but not a parameters file
    write("params_text.yaml", "just a sentence\n")
    write("params_list.yaml", "- 1\n- 2\n")
    write("params_no_ros_parameters.yaml", "/**:\n  kp: 3\n")
    write(
        "params_negative_kp.yaml",
        suite + "\n/**/controller:\n  ros__parameters:\n    kp: -1.0\n"
        if "/**/controller" not in suite
        else suite.replace("kp: 400.0", "kp: -1.0"),
    )
    write("params_string_kd.yaml", suite.replace("kd: 40.0", "kd: fast"))

    def shared(line: str) -> str:  # the suite file with one shared value (NAO's are its defaults)
        return f"/**:\n  ros__parameters:\n    {line}\n" + suite

    write("params_nan_mass.yaml", shared("object_mass: .nan"))
    write("params_short_grasp.yaml", shared("grasp_nao: [1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]"))
    write("params_grasp_strings.yaml", shared("grasp_nao: [a, -0.25, 1.3, 1.2, 0.0, 0.2, 0.25, -1.3, -1.2, 0.0]"))
    write("params_int_scheme.yaml", shared("initial_scheme: 4"))
    write("params_unknown_scheme.yaml", shared('initial_scheme: "999"'))
    write("params_huge_sides.yaml", shared("object_sides: [1.0e+300, 1.0, 1.0]"))
    write("a_file.txt", "not a directory\n")
    return files


def probe_changes(files: dict[str, pathlib.Path]) -> list[str]:
    """The fixtures that a test changed (a bag repaired in place would hide a bug)."""
    return [
        name
        for name in ("bag_cut", "bag_cut_with_metadata")
        if (files[name] / "metadata.yaml").exists() != name.endswith("with_metadata")
    ]


if __name__ == "__main__":  # pragma: no cover - look at the fixtures by hand
    print(make_fixtures(pathlib.Path(sys.argv[1])))
