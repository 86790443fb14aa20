"""The study report page in a real headless browser (Debian's chromium, driven by Playwright
over the DevTools protocol): it loads with no network and no console error, both figures
render one column per scheme, hovering a column shows its numbers, and a screenshot of the
page is taken: to a temporary file, or to $NAO_COOP_REPORT_SCREENSHOT (``make docs-images`` sets it
to docs/img/report.png, shown in docs/study.md; a test never writes into the tree itself).

Skipped, with the reason, where there is no chromium or no Playwright.
"""

from __future__ import annotations

import os
import pathlib
import shutil

import pytest

from nao_coop_dynamics.report.report import build_report, scheme_label
from nao_coop_dynamics.report.report_io import load_paper_findings, load_results

ROOT = pathlib.Path(__file__).resolve().parents[2]
RESULTS = ROOT / "docs" / "study" / "results"  # committed study runs (the ones docs/study.md describes)
SCREENSHOT_VARIABLE = "NAO_COOP_REPORT_SCREENSHOT"  # where make docs-images wants the picture


def _chromium() -> str | None:
    for name in (os.environ.get("CHROMIUM"), "chromium", "chromium-browser"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


@pytest.fixture(scope="module")
def browser():
    sync_api = pytest.importorskip("playwright.sync_api", reason="Playwright (requirements.txt) is not installed")
    executable = _chromium()
    if executable is None:
        pytest.skip("no chromium on PATH: install it with 'apt-get install chromium' (make setup does as root)")
    with sync_api.sync_playwright() as playwright:
        # --no-sandbox: chromium refuses its sandbox as root, which CI is
        browser = playwright.chromium.launch(executable_path=executable, headless=True, args=["--no-sandbox"])
        yield browser
        browser.close()


@pytest.fixture(scope="module")
def page_file(tmp_path_factory):
    paper = load_paper_findings()
    results = load_results(RESULTS, paper)
    other = load_results(RESULTS.parent / "results_paper_literal", paper)  # a second run beside the findings
    path = tmp_path_factory.mktemp("report") / "report.html"
    path.write_text(build_report(results, (other,)), encoding="utf-8")
    return path, results


def test_report_renders_in_chromium(browser, page_file, tmp_path):
    path, results = page_file
    screenshot = pathlib.Path(os.environ.get(SCREENSHOT_VARIABLE) or tmp_path / "report.png")
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    errors, requests = [], []
    page.on("console", lambda message: errors.append(message.text) if message.type == "error" else None)
    page.on("pageerror", lambda error: errors.append(str(error)))

    def route(request_route):  # anything but the page itself would need the network: refuse and record it
        url = request_route.request.url
        if url == path.as_uri():
            request_route.continue_()
        else:
            requests.append(url)
            request_route.abort()

    page.route("**/*", route)
    page.goto(path.as_uri(), wait_until="load")
    assert requests == [], f"the page asked for external resources: {requests}"

    for figure, rows in (("#fig14", results.bands), ("#fig15", results.violations)):
        columns = page.locator(f"{figure} g.col")
        assert columns.count() == len(rows)
        box = page.locator(figure).bounding_box()
        assert box is not None and box["width"] > 600 and box["height"] > 150, f"{figure} not laid out: {box}"
        bars = page.locator(f"{figure} rect.bar")
        assert bars.count() > len(rows)  # stacked / paired bars
        heights = page.eval_on_selector_all(f"{figure} rect.bar", "els => els.map(e => e.getBBox().height)")
        assert min(heights) > 0

        # hover the column of one scheme: the tooltip shows its label and counts
        index = len(rows) // 2
        columns.nth(index).locator("rect.hit").hover()
        tip = page.locator("#tip")
        assert tip.is_visible()
        text = tip.inner_text()
        row = rows[index]
        assert f"no. {scheme_label(row)}" in text and row["run_mask"] in text
        key = "failed (closure / branch jump)" if figure == "#fig14" else "above peak torque"
        expected = row["failed"] if figure == "#fig14" else row["peak"]
        assert f"{key}: {expected}" in text
        page.mouse.move(0, 0)
        assert not tip.is_visible()

    assert page.locator("#findings tbody tr").count() == 8
    assert page.locator("#ranking tbody tr").count() == len(results.summary["ranking"])
    # a click on a column of the ranking sorts by it, a second click reverses
    header = page.locator("#ranking thead th", has_text="median eta")
    column = page.eval_on_selector(
        "#ranking thead", "h => [...h.rows[0].cells].findIndex(c => c.textContent.startsWith('median eta'))"
    )
    values = f"els => els.map(r => parseFloat(r.cells[{column}].textContent))"
    header.click()
    ascending = [v for v in page.eval_on_selector_all("#ranking tbody tr", values) if v == v]
    assert ascending == sorted(ascending) and len(ascending) > 1
    header.click()
    descending = [v for v in page.eval_on_selector_all("#ranking tbody tr", values) if v == v]
    assert descending == sorted(descending, reverse=True)
    page.locator("#ranking thead th", has_text="rank").first.click()  # back to the ranking's order
    # a tooltip in the picture: at the top of the page, where the full-page capture (which
    # resizes the viewport to the page) leaves the mouse over the same column
    page.evaluate("window.scrollTo(0, 0)")
    page.locator("#fig14 g.col").nth(5).locator("rect.hit").hover()
    assert page.locator("#tip").is_visible()
    screenshot.parent.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(screenshot), full_page=True)
    assert screenshot.stat().st_size > 10_000
    assert errors == [], f"console errors: {errors}"
    page.close()
