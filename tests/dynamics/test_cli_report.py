"""``nao-coop report`` (cli/report.py): a study's results as one HTML page, more runs beside the
first; a directory that is no study's results, a bad paper file or an unwritable page is one
line, exit 2."""

from __future__ import annotations

import pathlib
import shutil

import pytest

from nao_coop_dynamics.cli.main import main
from nao_coop_dynamics.report.report import build_report
from nao_coop_dynamics.report.report_io import load_paper_findings, load_results

RESULTS = pathlib.Path(__file__).resolve().parents[2] / "docs" / "study" / "results"
LITERAL = RESULTS.parent / "results_paper_literal"


def test_command_writes_the_page(tmp_path, capsys):
    out = tmp_path / "report.html"
    assert main(["report", str(RESULTS), "--out", str(out)]) == 0
    page = out.read_text()
    paper = load_paper_findings()
    assert page == build_report(load_results(str(RESULTS), paper))
    kib = len(page.encode()) / 1024
    assert capsys.readouterr().out == f"wrote {out} ({kib:.0f} KiB, self-contained)\n"


def test_more_runs_are_read_and_shown(tmp_path, capsys):
    out = tmp_path / "report.html"
    assert main(["report", str(RESULTS), str(LITERAL), "--out", str(out)]) == 0
    paper = load_paper_findings()
    assert out.read_text() == build_report(load_results(str(RESULTS), paper), (load_results(str(LITERAL), paper),))


@pytest.mark.parametrize("target", ["missing_dir", "empty_dir", "bad_out", "bad_more", "bad_paper"])
def test_command_bad_input_is_one_line(tmp_path, capsys, target):
    (tmp_path / "empty_dir").mkdir()
    (tmp_path / "paper.yaml").write_text("findings: [unclosed\n")
    results = {"missing_dir": tmp_path / "nope", "empty_dir": tmp_path / "empty_dir"}.get(target, RESULTS)
    out = tmp_path / ("no/such/dir/r.html" if target == "bad_out" else "r.html")
    argv = ["report", str(results)]
    argv += [str(tmp_path / "empty_dir")] if target == "bad_more" else []
    argv += ["--paper", str(tmp_path / "paper.yaml")] if target == "bad_paper" else []
    assert main([*argv, "--out", str(out)]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1 and captured.err.startswith("nao-coop: ")
    assert not out.exists()


def test_a_results_directory_missing_a_file_names_it(tmp_path, capsys):
    partial = tmp_path / "partial"
    shutil.copytree(RESULTS, partial)
    removed = sorted(p for p in partial.iterdir() if p.suffix in (".csv", ".json"))[0]
    removed.unlink()
    assert main(["report", str(partial), "--out", str(tmp_path / "r.html")]) == 2
    assert removed.name in capsys.readouterr().err
