"""A described robot's study page (report/pair_report.py): every scheme in the searchable table,
the best ones by median eta, the band counts, text escaped, no external resource; 3003 schemes
(Baxter's) in well under a second; the search filtering rows in a real browser where there is one."""

from __future__ import annotations

import base64
import math
import random
import re
import shutil
import time

import pytest

from nao_coop_dynamics.report.pair_report import (
    BEST,
    PairStudyResults,
    band_totals,
    build_pair_report,
    ranked,
)

PNG = b"\x89PNG\r\n\x1a\n" + b"not really a picture"
EDGES = [1.0, 10.0, 100.0]
JOINTS = [f"left_j{k}" for k in range(7)] + [f"right_j{k}" for k in range(7)]


def synthetic(count: int, trajectories: int = 5, seed: int = 0) -> PairStudyResults:
    """``count`` schemes of 8 joints of 14, in no order, a few never ok, one with markup in its name."""
    rng = random.Random(seed)
    schemes, seen = [], set()
    while len(schemes) < count:
        chosen = tuple(sorted(rng.sample(range(14), 8)))
        if chosen in seen:
            continue
        seen.add(chosen)
        mask = "".join("1" if j in chosen else "0" for j in range(7)) + "-"
        mask += "".join("1" if j in chosen else "0" for j in range(7, 14))
        ok = 0 if len(schemes) % 17 == 3 else rng.randint(1, trajectories)
        cuts = [0, *sorted(rng.randint(0, ok) for _ in EDGES), ok]
        bands = [b - a for a, b in zip(cuts, cuts[1:])]
        schemes.append(
            {
                "scheme": mask,
                "trajectories": trajectories,
                "ok": ok,
                "median_eta": math.nan if ok == 0 else 10 ** rng.uniform(-1, 3),
                "above_peak_torque": rng.randint(0, ok),
                "bands": bands,
                "actuated": " ".join(JOINTS[j] for j in chosen),
            }
        )
    schemes[-1]["actuated"] = "<b>left&right</b>"
    summary = {
        "robot": {"urdf": "/somewhere/<pair>.urdf"},
        "name": "pair<&>",
        "mode": "shared",
        "mode_reason": "auto: more than 100000 per-scheme paths",
        "eta_variant": "paper: integral of tau^T tau dt (eq. 48)",
        "mobility": 8,
        "schemes": count,
        "trajectories": trajectories,
        "eta_bands": EDGES,
        "wall_time_s": 12.5,
        "workers": 2,
        "workers_why": "requested",
        "rows": count * trajectories,
        "not_ok": sum(trajectories - s["ok"] for s in schemes),
        "best": [],
    }
    return PairStudyResults(summary, schemes, PNG, "results/<dir>")


def table(page: str, table_id: str) -> list[tuple[int, str]]:
    """(rank, mask) of each row of the table ``table_id``."""
    body = re.search(rf'<table id="{table_id}">.*?<tbody>(.*?)</tbody>', page, re.S).group(1)
    return [(int(rank), mask) for rank, mask in re.findall(r"<tr><td>(\d+)</td><td><code>([^<]*)</code>", body)]


def test_every_scheme_is_in_the_searchable_table_once():
    results = synthetic(200)
    page = build_pair_report(results)
    rows = table(page, "schemes")
    assert sorted(mask for _, mask in rows) == sorted(s["scheme"] for s in results.schemes)
    assert [rank for rank, _ in rows] == list(range(1, 201))
    assert 'id="search"' in page and '<b id="shown">200</b> of 200 shown' in page


def test_the_best_are_the_lowest_median_eta_in_order_and_the_never_ok_last():
    results = synthetic(200)
    page = build_pair_report(results)
    by_mask = {s["scheme"]: s for s in results.schemes}
    best = [by_mask[mask]["median_eta"] for _, mask in table(page, "best")]
    every = sorted(s["median_eta"] for s in results.schemes if s["ok"])
    assert len(best) == BEST and best == every[:BEST]
    medians = [by_mask[mask]["median_eta"] for _, mask in table(page, "schemes")]
    never = sum(s["ok"] == 0 for s in results.schemes)
    assert never and all(math.isnan(m) for m in medians[-never:]) and medians[:-never] == every
    assert [s["scheme"] for s in ranked(results.schemes)] == [mask for _, mask in table(page, "schemes")]


def test_the_headline_names_the_robot_the_mode_and_why_the_variant_and_the_sizes():
    page = build_pair_report(synthetic(50))
    header = re.search(r"<header>(.*?)</header>", page, re.S).group(1)
    for words in ("pair&lt;&amp;&gt;", "mode shared (auto: more than 100000 per-scheme paths)", "eta paper: integral"):
        assert words in header
    assert "5 trajectories per scheme, 50 admissible schemes" in header and "wall time 12.5 s" in header
    assert "2 workers (requested)" in page


def test_text_is_escaped_and_nothing_is_fetched():
    page = build_pair_report(synthetic(40))
    assert "<b>left&right</b>" not in page and "&lt;b&gt;left&amp;right&lt;/b&gt;" in page
    assert "pair<&>" not in page and "results/<dir>" not in page and "results/&lt;dir&gt;" in page
    assert not re.search(r"""(src|href)=["']?(https?:|//)""", page) and "<link" not in page
    assert "<script src" not in page and page.count("<script>") == 1


def test_the_distribution_is_the_studys_png_inline():
    page = build_pair_report(synthetic(10))
    assert f'src="data:image/png;base64,{base64.b64encode(PNG).decode()}"' in page


def test_the_band_counts_add_up_over_every_scheme_and_the_best():
    results = synthetic(120)
    every, failed = band_totals(results.schemes, len(EDGES) + 1)
    assert sum(every) + failed == 120 * 5
    page = build_pair_report(results)
    bands = re.search(r'<table id="bands">.*?<tbody>(.*?)</tbody>', page, re.S).group(1)
    cells = [[int(n) for n in re.findall(r"<td>(\d+)</td>", row)] for row in bands.split("</tr>")[:-1]]
    assert [row[0] for row in cells] == [*every, failed]
    top, top_failed = band_totals(ranked(results.schemes)[:BEST], len(EDGES) + 1)
    assert [row[1] for row in cells] == [*top, top_failed]
    assert re.findall(r"<th>(eta [^<]*)</th>", page)[:4] == ["eta &lt;1", "eta 1-10", "eta 10-100", "eta &gt;100"]


def test_3003_schemes_build_in_well_under_a_second():
    results = synthetic(3003, trajectories=300)
    start = time.perf_counter()
    page = build_pair_report(results)
    assert time.perf_counter() - start < 1.0
    assert len(table(page, "schemes")) == 3003 and len(page.encode()) < 2_000_000


def test_the_search_filters_the_rows_in_a_browser(tmp_path):
    sync_api = pytest.importorskip("playwright.sync_api", reason="Playwright (requirements.txt) is not installed")
    executable = shutil.which("chromium") or shutil.which("chromium-browser")
    if executable is None:
        pytest.skip("no chromium on PATH: install it with 'apt-get install chromium'")
    results = synthetic(300)
    path = tmp_path / "report.html"
    path.write_text(build_pair_report(results), encoding="utf-8")
    with sync_api.sync_playwright() as playwright:
        # --no-sandbox: chromium refuses its sandbox as root, which CI is
        browser = playwright.chromium.launch(executable_path=executable, headless=True, args=["--no-sandbox"])
        page = browser.new_page()
        errors = []
        page.on("pageerror", lambda error: errors.append(str(error)))
        page.goto(path.as_uri(), wait_until="load")
        visible = "rows => rows.filter(row => row.style.display !== 'none').length"
        for query, expected in (
            ("left_j2 RIGHT_J5", lambda s: "left_j2" in s["actuated"] and "right_j5" in s["actuated"]),
            (results.schemes[7]["scheme"][:6], lambda s: results.schemes[7]["scheme"][:6] in s["scheme"]),
            ("", lambda s: True),
        ):
            page.fill("#search", query)
            count = sum(map(expected, results.schemes))
            assert page.eval_on_selector_all("#schemes tbody tr", visible) == count, query
            assert page.inner_text("#shown") == str(count)
        browser.close()
    assert errors == []
