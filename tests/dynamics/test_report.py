"""The study report page (pure builder; its command: test_cli_report.py): self-contained, one
column per scheme, bar heights proportional to the counts, the numbers in each column's tooltip."""

from __future__ import annotations

import dataclasses
import html.parser
import pathlib
import re

import pytest

from nao_coop_dynamics.report.report import build_report, figure14_svg, scheme_label
from nao_coop_dynamics.report.report_io import load_paper_findings, load_results
from nao_coop_dynamics.study.study import band_labels

RESULTS = pathlib.Path(__file__).resolve().parents[2] / "docs" / "study" / "results"
LABELS = band_labels((0.5, 2.0, 10.0, 100.0))


@pytest.fixture(scope="module")
def results():
    return load_results(RESULTS, load_paper_findings())


class _Collector(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.tags, self.stack, self.columns = [], [], []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        self.tags.append((tag, attrs))
        if tag == "g" and attrs.get("class") == "col":
            self.columns.append({"rects": [], "title": ""})
        elif tag == "rect" and attrs.get("class") == "bar" and self.columns:
            self.columns[-1]["rects"].append(attrs)
        self.stack.append(tag)

    def handle_endtag(self, tag):
        self.stack.pop()

    def handle_data(self, data):
        if self.stack and self.stack[-1] == "title" and self.columns and "svg" in self.stack:
            self.columns[-1]["title"] += data


def test_page_is_self_contained(results):
    page = build_report(results)
    collector = _Collector()
    collector.feed(page)
    for tag, attrs in collector.tags:
        assert "src" not in attrs and tag not in ("link", "iframe", "img"), (tag, attrs)
        assert not str(attrs.get("href", "")).startswith(("http", "//")), (tag, attrs)
    # the only URL is the SVG namespace, which browsers never fetch
    assert set(re.findall(r"https?://[^\s\"'<>]+", page)) == {"http://www.w3.org/2000/svg"}
    assert page.startswith("<!DOCTYPE html>") and page.rstrip().endswith("</html>")


def test_fig14_bars_are_proportional_to_the_counts(results):
    collector = _Collector()
    collector.feed(figure14_svg(results.bands, LABELS, 20))
    assert len(collector.columns) == len(results.bands)
    heights = []
    for column, row in zip(collector.columns, results.bands):
        total = sum(row[label] for label in LABELS) + row["failed"]
        heights.append(sum(float(r["height"]) for r in column["rects"]) / total)
        for rect in column["rects"]:
            band = rect["data-band"]
            assert float(rect["height"]) == pytest.approx(row[band] * heights[0], abs=0.11)
        assert f"no. {scheme_label(row)}" in column["title"]
        assert all(f"eta {label}: {row[label]}" in column["title"] for label in LABELS)
    assert max(heights) - min(heights) < 0.06  # the same scale in every column


def test_text_is_escaped(results):
    page = build_report(dataclasses.replace(results, source="<script>alert(1)</script>"))
    assert "<script>alert(1)" not in page and "&lt;script&gt;alert(1)" in page


def test_committed_page_is_up_to_date(results):
    """docs/study/report.html is what the builder makes of the two committed runs (regenerate it
    with ``nao-coop report docs/study/results docs/study/results_paper_literal --out docs/study/report.html``)."""
    committed = (RESULTS.parent / "report.html").read_text(encoding="utf-8")
    other = load_results(RESULTS.parent / "results_paper_literal", results.paper)
    assert committed == build_report(
        dataclasses.replace(results, source="docs/study/results"),
        (dataclasses.replace(other, source="docs/study/results_paper_literal"),),
    )


def test_more_runs_sit_beside_the_first(results):
    other_summary = {
        **results.summary,
        "inertia_source": "paper_literal",
        "settings": {**results.summary["settings"], "t_final": 2.0},
    }
    bands = [dict(b) for b in results.bands]
    good = next(b for b in bands if b["paper_number"] == 60 and b["mask"] == b["run_mask"])
    bad = next(b for b in bands if b["paper_number"] == 61 and b["mask"] == b["run_mask"])
    for label in LABELS:  # the paper's 60 / 61 the other way round in the second run
        good[label], bad[label] = bad[label], good[label]
    other = dataclasses.replace(results, summary=other_summary, bands=bands)
    page = build_report(results, (other,))
    table = page[page.index('<table id="findings">') : page.index("</table>", page.index('<table id="findings">'))]
    assert table.count("nao_urdf, t_final 1 s") == 8 and table.count("paper_literal, t_final 2 s") == 8
    row = next(r for r in table.split("<tr>") if "no. 60 is good" in r)
    assert row.count('class="verdict"') == 2 and ">opposite<" in row and ">reproduced<" in row
    # the figures and the ranking are the first run's
    assert page.count('<g class="col"') == 2 * len(results.bands)
