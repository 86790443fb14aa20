"""The study report page: one self-contained HTML file from a study's results.

Fig. 14 and 15 are inline SVG: every scheme's column carries its numbers in a ``<title>``
(the browser's own tooltip where scripts are off) that a small inline script shows as a
tooltip on hover. No external resource: the page opens with no network. Pure: results
dicts in, an HTML string out (files: :mod:`report_io`).
"""

from __future__ import annotations

import html
import json
import math
from dataclasses import dataclass

from nao_coop_dynamics.study.findings import Finding, findings
from nao_coop_dynamics.study.study import band_labels, kinematic_reasons
from nao_coop_kinematics.schemes import parse_mask

BAND_COLOURS = ("#1a9850", "#91cf60", "#fee08b", "#fc8d59", "#d73027")
FAILED_COLOUR = "#b0b0b0"
PEAK_COLOUR, NOMINAL_COLOUR = "#d73027", "#fc8d59"
VERDICT_COLOURS = {
    "reproduced": "#1a7f37",
    "partly": "#9a6700",
    "differs": "#cf222e",
    "opposite": "#8250df",
    "not run": "#6e7781",
}


@dataclass(frozen=True)
class StudyResults:
    """What ``nao-coop study --out DIR`` wrote, read back.

    Attributes:
        summary: ``summary.json`` (settings, ranking, recommended, mirror_pairs, versions).
        bands: ``bands.csv`` rows, numbers as numbers.
        violations: ``torque_violations.csv`` rows, numbers as numbers.
        paper: the paper's findings (``config/paper_study.yaml``).
        source: where the results were read from, shown on the page.
    """

    summary: dict
    bands: list[dict]
    violations: list[dict]
    paper: dict
    source: str = ""


def escape(value) -> str:
    """Any value as HTML text, quotes escaped too (safe in an attribute)."""
    return html.escape(str(value), quote=True)


def number_text(value, digits: int = 3) -> str:
    """A float in ``digits`` significant digits, NaN as "n/a" and inf as "inf"; anything else as str."""
    if isinstance(value, float):
        if math.isnan(value):
            return "n/a"
        if math.isinf(value):
            return "inf"
        return f"{value:.{digits}g}"
    return str(value)


def scheme_label(row: dict) -> str:
    """Table 2 number, with ``m`` when the study ran its mirror."""
    return f"{row['paper_number']}{'m' if row['mask'] != row['run_mask'] else ''}"


# ------------------------------------------------------------------ figures
@dataclass(frozen=True)
class _Frame:
    """The plot area of a bar chart: one column per scheme."""

    columns: int
    y_max: float
    left: float = 46.0
    top: float = 12.0
    height: float = 250.0
    step: float = 14.0
    bottom: float = 46.0

    @property
    def width(self) -> float:
        return self.left + self.columns * self.step + 12.0

    @property
    def total_height(self) -> float:
        return self.top + self.height + self.bottom

    def x(self, column: int) -> float:
        return self.left + column * self.step

    def y(self, value: float) -> float:
        return self.top + self.height * (1.0 - value / self.y_max)


def _nice_ticks(y_max: float) -> list[float]:
    raw = y_max / 5.0
    magnitude = 10 ** math.floor(math.log10(raw)) if raw > 0 else 1.0
    step = next(m * magnitude for m in (1, 2, 2.5, 5, 10) if m * magnitude >= raw)
    return [i * step for i in range(int(y_max // step) + 1)]


def _axes(frame: _Frame, labels: list[str], y_title: str, x_title: str) -> list[str]:
    parts = []
    for tick in _nice_ticks(frame.y_max):
        y = frame.y(tick)
        parts.append(f'<line class="grid" x1="{frame.left}" x2="{frame.width - 12}" y1="{y:.1f}" y2="{y:.1f}"/>')
        parts.append(f'<text class="tick" x="{frame.left - 5}" y="{y + 3:.1f}" text-anchor="end">{tick:g}</text>')
    base = frame.y(0)
    parts.append(f'<line class="axis" x1="{frame.left}" x2="{frame.width - 12}" y1="{base:.1f}" y2="{base:.1f}"/>')
    for i, label in enumerate(labels):
        x = frame.x(i) + frame.step / 2
        parts.append(
            f'<text class="xtick" x="{x:.1f}" y="{base + 6:.1f}" '
            f'transform="rotate(-90 {x:.1f} {base + 6:.1f})" text-anchor="end">{escape(label)}</text>'
        )
    mid = frame.top + frame.height / 2
    parts.append(
        f'<text class="title" x="12" y="{mid:.1f}" transform="rotate(-90 12 {mid:.1f})" '
        f'text-anchor="middle">{escape(y_title)}</text>'
    )
    parts.append(
        f'<text class="title" x="{frame.left + frame.columns * frame.step / 2:.1f}" '
        f'y="{frame.total_height - 4:.1f}" text-anchor="middle">{escape(x_title)}</text>'
    )
    return parts


def _svg(frame: _Frame, figure_id: str, label: str, body: list[str]) -> str:
    return (
        f'<svg id="{figure_id}" class="figure" viewBox="0 0 {frame.width:.0f} {frame.total_height:.0f}" '
        f'role="img" aria-label="{escape(label)}" xmlns="http://www.w3.org/2000/svg">' + "".join(body) + "</svg>"
    )


def _column(frame: _Frame, i: int, tip: str, bars: list[str], number) -> str:
    """A scheme's bars and a transparent full-height target that carries the tooltip."""
    hit = f'<rect class="hit" x="{frame.x(i):.1f}" y="{frame.top}" width="{frame.step:.1f}" height="{frame.height}"/>'
    return f'<g class="col" data-scheme="{escape(number)}"><title>{escape(tip)}</title>' + "".join(bars) + hit + "</g>"


def figure14_svg(bands: list[dict], labels: list[str], trajectories: int) -> str:
    """Fig. 14: for each scheme, how many trajectories fall in each band of eta, stacked.

    Args:
        bands: ``bands.csv`` rows.
        labels: the band labels, lowest first.
        trajectories: the study's number of trajectories (the height of a full column).

    Returns:
        An ``<svg>`` element.
    """
    frame = _Frame(len(bands), max([trajectories] + [sum(int(b[k]) for k in labels) + int(b["failed"]) for b in bands]))
    body = _axes(
        frame,
        [scheme_label(b) for b in bands],
        "trajectories",
        "actuation scheme (Table 2 number; m: run as its mirror)",
    )
    width = frame.step * 0.8
    for i, row in enumerate(bands):
        bars, bottom = [], 0
        for label, colour in list(zip(labels, BAND_COLOURS)) + [("failed", FAILED_COLOUR)]:
            count = int(row[label])
            if count:
                y_top, y_bottom = frame.y(bottom + count), frame.y(bottom)
                bars.append(
                    f'<rect class="bar" data-band="{escape(label)}" x="{frame.x(i) + frame.step * 0.1:.1f}" '
                    f'y="{y_top:.1f}" width="{width:.1f}" height="{y_bottom - y_top:.1f}" fill="{colour}"/>'
                )
            bottom += count
        lines = [f"no. {scheme_label(row)}  {row['run_mask']}  (joints {' '.join(map(str, _joints(row)))})"]
        lines += [f"eta {label}: {int(row[label])}" for label in labels]
        lines += [
            f"failed (closure / branch jump): {int(row['failed'])}",
            f"median eta: {number_text(float(row['median_eta']))} N\u00b2 m\u00b2 s",
        ]
        body.append(_column(frame, i, "\n".join(lines), bars, row["paper_number"]))
    return _svg(frame, "fig14", "Fig. 14: power loss bands per scheme", body)


def figure15_svg(violations: list[dict]) -> str:
    """Fig. 15: for each scheme, the trajectories above the peak and the nominal torque.

    Args:
        violations: ``torque_violations.csv`` rows.

    Returns:
        An ``<svg>`` element.
    """
    frame = _Frame(len(violations), max([1] + [int(v["evaluated"]) for v in violations]))
    body = _axes(
        frame,
        [scheme_label(v) for v in violations],
        "trajectories",
        "actuation scheme (Table 2 number; m: run as its mirror)",
    )
    half = frame.step * 0.4
    for i, row in enumerate(violations):
        bars = []
        for offset, key, colour in ((0.1, "peak", PEAK_COLOUR), (0.5, "nominal", NOMINAL_COLOUR)):
            count = int(row[key])
            if count:
                y = frame.y(count)
                bars.append(
                    f'<rect class="bar" data-kind="{key}" x="{frame.x(i) + frame.step * offset:.1f}" '
                    f'y="{y:.1f}" width="{half:.1f}" height="{frame.y(0) - y:.1f}" fill="{colour}"/>'
                )
        tip = "\n".join(
            [
                f"no. {scheme_label(row)}  {row['run_mask']}  (joints {' '.join(map(str, _joints(row)))})",
                f"above peak torque: {int(row['peak'])} of {int(row['evaluated'])} evaluated",
                f"above nominal torque: {int(row['nominal'])}",
                f"above speed limit: {int(row['speed'])}",
            ]
        )
        body.append(_column(frame, i, tip, bars, row["paper_number"]))
    return _svg(frame, "fig15", "Fig. 15: torque-limit violations per scheme", body)


def _joints(row: dict) -> list[int]:
    return parse_mask(row["run_mask"]).joint_numbers


def legend(items: list[tuple[str, str]]) -> str:
    """A row of colour swatches, each with its (text, colour)."""
    return (
        '<div class="legend">'
        + "".join(f'<span><i style="background:{colour}"></i>{escape(text)}</span>' for text, colour in items)
        + "</div>"
    )


# ------------------------------------------------------------------ tables
def _badge(verdict: str) -> str:
    return f'<span class="verdict" style="background:{VERDICT_COLOURS[verdict]}">{escape(verdict)}</span>'


def _findings_table(runs: list[tuple[str, list[Finding]]]) -> str:
    """One row per finding; with several runs, each run's figure and verdict under its label."""
    rows = []
    for k, first in enumerate(runs[0][1]):
        if len(runs) == 1:
            cells = f"<td>{escape(first.ours)}</td><td>{_badge(first.verdict)}</td>"
        else:  # each run's verdict beside its own figure
            cells = (
                "<td>"
                + "".join(
                    f'<div class="run">{_badge(found[k].verdict)} <b>{escape(label)}:</b> {escape(found[k].ours)}</div>'
                    for label, found in runs
                )
                + "</td>"
            )
        rows.append(f"<tr><td>{escape(first.claim)}</td><td>{escape(first.paper)}</td>{cells}</tr>")
    head = "<th>ours</th><th>verdict</th>" if len(runs) == 1 else "<th>ours, run by run, with the verdict</th>"
    return (
        f'<table id="findings"><thead><tr><th>the paper says</th><th>its numbers</th>{head}</tr></thead>'
        f"<tbody>{''.join(rows)}</tbody></table>"
    )


def run_label(summary: dict) -> str:
    """A study run in a few words: inertia source, t_final, trajectories."""
    settings = summary.get("settings", {})
    return (
        f"{summary.get('inertia_source', '?')}, t_final {number_text(_float(settings.get('t_final')))} s, "
        f"{settings.get('trajectories', '?')} trajectories"
    )


def run_findings(results: StudyResults) -> list[Finding]:
    """The paper's findings checked against one run."""
    settings = results.summary.get("settings", {})
    labels = band_labels(tuple(settings.get("bands", (0.5, 2.0, 10.0, 100.0))))
    return findings(
        results.bands,
        results.violations,
        results.summary.get("mirror_pairs") or [],
        labels,
        int(settings.get("trajectories", 0)),
        results.paper,
    )


def _ranking_table(ranking: list[dict], recommended: dict, paper_choice: int) -> str:
    rows = []
    for rank, entry in enumerate(ranking, start=1):
        criteria = len(kinematic_reasons(parse_mask(entry["run_mask"])))
        marks = []
        if recommended and entry["run_mask"] == recommended.get("run_mask"):
            marks.append("our")
        if int(entry["paper_number"]) == paper_choice:
            marks.append("the paper's")
        cls = ' class="chosen"' if marks else ""
        note = " and ".join(marks) + " recommendation" if marks else ""
        rows.append(
            f"<tr{cls}><td>{rank}</td><td>{escape(scheme_label(entry))}</td><td><code>{escape(entry['run_mask'])}"
            f"</code></td><td>{escape(' '.join(map(str, _joints(entry))))}</td>"
            f"<td>{int(entry['peak_violations'])}</td><td>{escape(number_text(_float(entry['median_eta'])))}</td>"
            f"<td>{criteria} of 4</td><td>{escape(note)}</td></tr>"
        )
    return (
        '<div class="scroll"><table id="ranking"><thead><tr><th>rank</th><th>no.</th><th>mask (as run)</th>'
        "<th>actuated joints</th><th>peak-torque violations</th><th>median eta [N\u00b2 m\u00b2 s]</th>"
        "<th>Section 9 criteria met</th><th></th></tr></thead><tbody>" + "".join(rows) + "</tbody></table></div>"
    )


def _float(value) -> float:
    if value is None:
        return math.nan
    if isinstance(value, str):
        return float(value)  # "inf" from summary.json
    return float(value)


def _settings_table(summary: dict, source: str) -> str:
    settings = dict(summary.get("settings", {}))
    extra = {
        "results": source,
        "inertia source": summary.get("inertia_source"),
        "robot config": summary.get("robot_config"),
        "schemes run": summary.get("schemes"),
        "(trajectory, scheme) paths": summary.get("rows"),
        "failed paths": summary.get("failed"),
        "wall time [s]": number_text(_float(summary.get("wall_time_s")), 4),
    }
    extra.update({f"version of {k}": v for k, v in summary.get("versions", {}).items()})
    rows = "".join(
        f"<tr><th>{escape(k)}</th><td>{escape(json.dumps(v) if isinstance(v, (dict, list)) else v)}</td></tr>"
        for k, v in {**settings, **extra}.items()
        if v is not None and v != ""
    )
    return f'<table id="settings">{rows}</table>'


# ------------------------------------------------------------------ page
# the look of both report pages (NAO's and a described robot's: pair_report.py)
CSS = """
:root{--fg:#1f2328;--muted:#59636e;--line:#d1d9e0;--bg:#f6f8fa}
*{box-sizing:border-box}
body{font:15px/1.45 system-ui,-apple-system,"Segoe UI",Roboto,"DejaVu Sans",sans-serif;color:var(--fg);
 margin:0;background:#fff}
header{background:#24292f;color:#fff;padding:20px 32px}
header h1{margin:0 0 4px;font-size:24px}
header p{margin:0;color:#d0d7de}
main{max-width:1280px;margin:0 auto;padding:8px 32px 40px}
h2{font-size:19px;margin:28px 0 6px;border-bottom:1px solid var(--line);padding-bottom:4px}
p.note{color:var(--muted);margin:4px 0 8px}
.cards{display:flex;gap:14px;flex-wrap:wrap;margin-top:18px}
.card{flex:1 1 220px;background:var(--bg);border:1px solid var(--line);border-radius:8px;padding:12px 14px}
.card b{display:block;font-size:20px}
.card span{color:var(--muted);font-size:13px}
svg.figure{width:100%;height:auto;display:block;background:#fff}
svg .grid{stroke:#eaeef2;stroke-width:1}
svg .axis{stroke:#57606a;stroke-width:1}
svg text{font-family:inherit;fill:#24292f}
svg .tick{font-size:10px}
svg .xtick{font-size:8px}
svg .title{font-size:12px}
svg .hit{fill:transparent}
svg .col:hover .hit{fill:rgba(9,105,218,.10)}
.legend{display:flex;flex-wrap:wrap;gap:14px;margin:4px 0;font-size:13px}
.legend i{display:inline-block;width:12px;height:12px;margin-right:5px;vertical-align:-1px;border-radius:2px}
table{border-collapse:collapse;width:100%;font-size:13.5px}
th,td{border-bottom:1px solid var(--line);padding:5px 8px;text-align:left;vertical-align:top}
thead th{background:var(--bg);position:sticky;top:0}
#ranking thead th{cursor:pointer}
#ranking thead th[data-order=ascending]::after{content:" \\25B2"}
#ranking thead th[data-order=descending]::after{content:" \\25BC"}
#findings td:first-child{font-weight:600;width:24%}
.run + .run{margin-top:4px}
.verdict{color:#fff;border-radius:10px;padding:1px 9px;font-size:12px;white-space:nowrap}
.scroll{max-height:440px;overflow:auto;border:1px solid var(--line);border-radius:6px}
tr.chosen td{background:#ddf4ff;font-weight:600}
#settings th{width:28%;font-weight:600;color:var(--muted)}
code{font:12.5px ui-monospace,"DejaVu Sans Mono",monospace}
#tip{position:absolute;pointer-events:none;background:#24292f;color:#fff;font-size:12.5px;padding:7px 9px;
 border-radius:6px;white-space:pre-line;display:none;box-shadow:0 3px 10px rgba(0,0,0,.25);z-index:9}
footer{color:var(--muted);font-size:12px;margin-top:30px}
"""

# The columns' <title> becomes the tooltip's text (and is removed, so that the browser's own
# tooltip does not show on top of it).
_SCRIPT = """
(function () {
  var tip = document.getElementById("tip");
  document.querySelectorAll("svg.figure g.col").forEach(function (col) {
    var title = col.querySelector("title");
    if (title) { col.setAttribute("data-tip", title.textContent); title.remove(); }
    col.addEventListener("mousemove", function (event) {
      tip.textContent = col.getAttribute("data-tip");
      tip.style.display = "block";
      // page coordinates (not fixed ones), kept inside the visible part of the page
      var x = event.pageX + 14, y = event.pageY + 14;
      if (x + tip.offsetWidth > window.scrollX + window.innerWidth - 8) { x = event.pageX - tip.offsetWidth - 14; }
      if (y + tip.offsetHeight > window.scrollY + window.innerHeight - 8) { y = event.pageY - tip.offsetHeight - 14; }
      tip.style.left = x + "px"; tip.style.top = y + "px";
    });
    col.addEventListener("mouseleave", function () { tip.style.display = "none"; });
  });
  // the ranking sorts by any column on a click (numbers as numbers; a second click reverses)
  var table = document.getElementById("ranking");
  table.querySelectorAll("thead th").forEach(function (th, index) {
    th.addEventListener("click", function () {
      var body = table.tBodies[0], rows = Array.prototype.slice.call(body.rows);
      var ascending = th.getAttribute("data-order") !== "ascending";
      table.querySelectorAll("thead th").forEach(function (h) { h.removeAttribute("data-order"); });
      th.setAttribute("data-order", ascending ? "ascending" : "descending");
      var key = function (row) {
        var text = row.cells[index].textContent, value = parseFloat(text);
        return isNaN(value) ? (text === "inf" ? Infinity : text) : value;
      };
      rows.sort(function (a, b) {
        var x = key(a), y = key(b), order = x < y ? -1 : x > y ? 1 : 0;
        return ascending ? order : -order;
      });
      rows.forEach(function (row) { body.appendChild(row); });
    });
  });
})();
"""


def build_report(results: StudyResults, others: tuple[StudyResults, ...] = ()) -> str:
    """The report page.

    Args:
        results: a study's results and the paper's findings (the figures, ranking and settings).
        others: more runs (another t_final, inertia source, ...), checked against the paper's
            findings beside the first.

    Returns:
        A complete HTML document with no external resource.
    """
    summary = results.summary
    settings = summary.get("settings", {})
    edges = tuple(settings.get("bands", (0.5, 2.0, 10.0, 100.0)))
    labels = band_labels(edges)
    trajectories = int(settings.get("trajectories", 0))
    found = run_findings(results)
    runs = [(run_label(summary), found)] + [(run_label(o.summary), run_findings(o)) for o in others]
    ranking = summary.get("ranking") or []
    best = summary.get("recommended") or {}
    paper_choice = int(results.paper["recommended"]["number"])
    title = (
        f"{trajectories} trajectories per scheme, t_final {number_text(_float(settings.get('t_final')))} s, "
        f"inertia {summary.get('inertia_source', '?')}, seed {settings.get('seed', '?')}, "
        f"schemes: {settings.get('schemes', '?')}"
    )
    tally = {v: sum(f.verdict == v for f in found) for v in ("reproduced", "partly", "differs", "opposite")}
    cards = [
        (
            f"no. {best.get('paper_number', '-')} {best.get('run_mask', '')}",
            "our recommended scheme (best-ranked that meets all kinematic criteria of Section 9)",
        ),
        (
            f"no. {ranking[0]['paper_number']} {ranking[0]['run_mask']}" if ranking else "-",
            "top of the ranking (fewest peak-torque violations, then lowest median eta)",
        ),
        (
            f"{summary.get('failed', 0)} of {summary.get('rows', 0)}",
            "(trajectory, scheme) paths that failed to close or jumped branch (grey in Fig. 14)",
        ),
        (", ".join(f"{n} {v}" for v, n in tally.items() if n) or "-", "the paper's findings against ours"),
    ]
    band_legend = [(f"eta {label}", colour) for label, colour in zip(labels, BAND_COLOURS)]
    band_legend.append(("closure failure / branch jump", FAILED_COLOUR))
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        "<title>nao-coop: actuation-scheme study</title>",
        f"<style>{CSS}</style></head><body>",
        "<header><h1>Actuation schemes of two cooperating NAO arms: the study</h1>",
        f"<p>Power loss and torque limits of every scheme (Fig. 14-15 of Long, Khalil and Caro), {escape(title)}</p>"
        "</header><main>",
        '<div class="cards">'
        + "".join(f'<div class="card"><b>{escape(a)}</b><span>{escape(b)}</span></div>' for a, b in cards)
        + "</div>",
        "<h2>Fig. 14: power loss</h2>",
        '<p class="note">For each scheme, how many trajectories have their power loss '
        "eta = \u222b \u03c4\u1d40\u03c4 dt (N\u00b2 m\u00b2 s) in each band. Hover a column for its numbers.</p>",
        legend(band_legend),
        figure14_svg(results.bands, labels, trajectories),
        "<h2>Fig. 15: torque limits</h2>",
        '<p class="note">For each scheme, how many of its evaluated trajectories need more than a motor\'s peak '
        "or nominal torque at some instant. Hover a column for its numbers.</p>",
        legend([("above peak torque", PEAK_COLOUR), ("above nominal torque", NOMINAL_COLOUR)]),
        figure15_svg(results.violations),
        "<h2>The paper's findings against ours</h2>",
        f'<p class="note">Each claim of Sections 8.2 and 9, with the paper\'s numbers (of '
        f"{escape(results.paper['trajectories'])} trajectories) and the same quantity from "
        + ("these results." if not others else f"each of the {len(runs)} runs (the figures: the first).")
        + "</p>",
        _findings_table(runs),
        "<h2>Ranking</h2>",
        '<p class="note">By peak-torque violations, then median eta (click a column to sort by it). Highlighted: our '
        "recommended scheme and the paper's (no. " + escape(paper_choice) + ").</p>",
        _ranking_table(ranking, best, paper_choice),
        "<h2>Settings</h2>",
        _settings_table(summary, results.source),
        "<footer>Written by <code>nao-coop report</code> from the files of <code>nao-coop study --out</code>; "
        "self-contained: no network needed.</footer>",
        '</main><div id="tip" role="tooltip"></div>',
        f"<script>{_SCRIPT}</script>",
        "</body></html>",
    ]
    return "\n".join(parts)
