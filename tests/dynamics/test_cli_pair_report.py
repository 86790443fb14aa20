"""``nao-coop report`` of a described robot's study (cli/report.py): a real tiny study of two
SO-101s reported, its robot named again or refused in one line, NAO's options (MORE_DIR, --paper)
refused for it, and a damaged directory one line naming the file, exit 2."""

from __future__ import annotations

import contextlib
import io
import pathlib
import shutil

import pytest
from cli_runner import runner

from nao_coop_dynamics.cli.main import main
from nao_coop_dynamics.report.pair_report import build_pair_report
from nao_coop_dynamics.report.pair_report_io import load_pair_results

run = runner(main)
ROOT = pathlib.Path(__file__).resolve().parents[2]
NAO_RESULTS = ROOT / "docs" / "study" / "results"


@pytest.fixture(scope="module")
def study(tmp_path_factory) -> pathlib.Path:
    """A real study of two SO-101s, 2 trajectories of few samples (about a second)."""
    out = tmp_path_factory.mktemp("so101_study")
    argv = ["--robot", "so101_pair", "study", "--trajectories", "2", "--samples", "20", "--workers", "1"]
    with contextlib.redirect_stdout(io.StringIO()):
        assert main([*argv, "--out", str(out)]) == 0
    return out


@pytest.mark.parametrize("robot", [[], ["--robot", "so101_pair"], ["--robot", "config/robots/so101_pair.yaml"]])
def test_the_page_of_a_pair_study(capsys, tmp_path, study, robot):
    out = tmp_path / "report.html"
    code, stdout, err = run(capsys, *robot, "report", str(study), "--out", str(out))
    assert code == 0, err
    page = out.read_text(encoding="utf-8")
    assert page == build_pair_report(load_pair_results(study))
    assert stdout == f"wrote {out} ({len(page.encode()) / 1024:.0f} KiB, self-contained)\n"
    assert "Actuation schemes of so101_pair: the study" in page and "of 209 shown" in page
    assert page.count("<tr><td>") >= 209 + 30  # every scheme, and the best 30 again


def test_nao_s_report_is_unchanged_by_robot_nao_t14(capsys, tmp_path):
    plain, named = tmp_path / "a.html", tmp_path / "b.html"
    assert run(capsys, "report", str(NAO_RESULTS), "--out", str(plain))[0] == 0
    assert run(capsys, "--robot", "nao_t14", "report", str(NAO_RESULTS), "--out", str(named))[0] == 0
    assert plain.read_text() == named.read_text() and "Fig. 14" in plain.read_text()


REFUSALS = [
    (["--robot", "baxter"], "pair", [], "is a study of so101_pair, not baxter (--robot)"),
    (["--robot", "config/robots/ur5_pair.yaml"], "pair", [], "is a study of so101_pair, not config/robots/ur5_pair"),
    (["--robot", "so101_pair"], "nao", [], "is a study of nao_t14 (the paper's NAO model), not so101_pair (--robot)"),
    (["--robot", "nao_t14_urdf"], "nao", [], "is a study of nao_t14 (the paper's NAO model), not nao_t14_urdf"),
    ([], "pair", ["NAO"], "MORE_DIR is for NAO's runs side by side"),
    ([], "pair", ["--paper", "config/paper_study.yaml"], "--paper is NAO's (the paper's findings)"),
    ([], "nao", ["PAIR"], "is a described robot's study: NAO's runs only beside NAO's"),
    (["--arm-urdf", "a.urdf", "--tip", "t", "--bases", "0 0 0 0 0 0", "1 0 0 0 0 0"], "pair", [], "a quick look"),
    (["--inertia-source", "paper_literal"], "pair", [], "--config and --inertia-source are the paper model's"),
]


@pytest.mark.parametrize("before, kind, after, message", REFUSALS)
def test_what_the_report_of_a_study_refuses(capsys, tmp_path, study, before, kind, after, message):
    results = study if kind == "pair" else NAO_RESULTS
    after = [{"NAO": str(NAO_RESULTS), "PAIR": str(study)}.get(a, a) for a in after]
    out = tmp_path / "report.html"
    code, stdout, err = run(capsys, *before, "report", str(results), *after, "--out", str(out))
    assert code == 2 and message in err and "Traceback" not in err, err
    assert len(err.strip().splitlines()) == 1 and stdout == "" and not out.exists()


def _truncate(path: pathlib.Path) -> None:
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[:-3]))


DAMAGES = [
    ("schemes.csv", lambda p: p.unlink(), "missing schemes.csv"),
    ("summary.json", lambda p: p.write_text('{"name": "so101_pair", "mode"'), "summary.json: not JSON"),
    ("schemes.csv", lambda p: p.write_text(p.read_text().replace("median_eta", "median", 1)), "missing the columns"),
    ("schemes.csv", _truncate, "schemes.csv: 206 schemes, summary.json says 209"),
]


@pytest.mark.parametrize("name, spoil, message", DAMAGES)
def test_a_damaged_pair_study_is_one_line_naming_the_file(capsys, tmp_path, study, name, spoil, message):
    copy = tmp_path / "study"
    shutil.copytree(study, copy)
    spoil(copy / name)
    code, stdout, err = run(capsys, "--robot", "so101_pair", "report", str(copy), "--out", str(tmp_path / "r.html"))
    assert code == 2 and message in err and name in err and "Traceback" not in err, err
    assert len(err.strip().splitlines()) == 1 and err.startswith("nao-coop: ")


def test_a_missing_directory_with_a_described_robot_names_the_pair_study(capsys, tmp_path):
    code, _, err = run(capsys, "--robot", "so101_pair", "report", str(tmp_path / "nowhere"), "--out", "r.html")
    assert code == 2 and "not a directory (give the --out directory of nao-coop --robot R study)" in err
