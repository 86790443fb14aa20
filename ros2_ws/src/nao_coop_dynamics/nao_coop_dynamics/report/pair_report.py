"""A described robot's study as one self-contained HTML page (``nao-coop --robot R report``).

Made for thousands of schemes (Baxter's 3003): the study's own histogram of the schemes'
median eta, inlined as base64; the best :data:`BEST` schemes; every scheme in one table that a
small inline script filters by mask or joint name; the band counts. No external resource: the
page opens with no network. The look is NAO's page's (:data:`report.CSS`). Pure: the study's
files read back in, an HTML string out (files: :mod:`pair_report_io`).
"""

from __future__ import annotations

import base64
import json
import math
from dataclasses import dataclass

from nao_coop_dynamics.model.eta_weights import eta_unit
from nao_coop_dynamics.report.report import CSS, escape, legend, number_text
from nao_coop_dynamics.study.study import band_labels

BEST = 30  # schemes in the best table, as many as best_schemes.png shows
# pair_study_io's colours, so that the page's bands look like the study's figure
BAND_COLOURS = ("#1a9850", "#91cf60", "#d9ef8b", "#fee08b", "#fc8d59", "#d73027")
NOT_OK_COLOUR = "#bfbfbf"


@dataclass(frozen=True)
class PairStudyResults:
    """What ``nao-coop --robot R study --out DIR`` wrote, read back.

    Attributes:
        summary: ``summary.json`` (name, robot, mode, mode_reason, eta_variant, trajectories,
            schemes, eta_bands, wall_time_s, workers...).
        schemes: ``schemes.csv`` rows: scheme (mask), trajectories, ok, median_eta (NaN when
            never ok), above_peak_torque, bands (a count per eta band), actuated (joint names).
        distribution_png: the PNG of the schemes' median eta (``eta_distribution.png``).
        source: where the results were read from, shown on the page.
    """

    summary: dict
    schemes: list[dict]
    distribution_png: bytes
    source: str = ""


def ranked(schemes: list[dict]) -> list[dict]:
    """The schemes by median eta, lowest first, the never-ok ones (NaN) last; ties keep their order."""
    return sorted(schemes, key=lambda s: (math.isnan(s["median_eta"]), s["median_eta"]))


def band_totals(schemes: list[dict], bands: int) -> tuple[list[int], int]:
    """The (trajectory, scheme) paths in each of ``bands`` eta bands, and those not ok, over ``schemes``."""
    totals = [sum(s["bands"][k] for s in schemes) for k in range(bands)]
    return totals, sum(s["trajectories"] - s["ok"] for s in schemes)


def _colour(k: int) -> str:
    return BAND_COLOURS[k % len(BAND_COLOURS)]


def _band_bar(entry: dict, labels: list[str]) -> str:
    """A scheme's trajectories per band as one stacked bar (its numbers in each segment's title)."""
    total = max(entry["trajectories"], 1)
    segments = [(f"eta {label}", entry["bands"][k], _colour(k)) for k, label in enumerate(labels)]
    segments.append(("not ok", entry["trajectories"] - entry["ok"], NOT_OK_COLOUR))
    return (
        '<div class="bandbar">'
        + "".join(
            f'<i style="width:{100 * count / total:.1f}%;background:{colour}" title="{escape(f"{text}: {count}")}"></i>'
            for text, count, colour in segments
            if count
        )
        + "</div>"
    )


def _rows(entries: list[tuple[int, dict]], labels: list[str], bars: bool) -> str:
    """One ``<tr>`` per (rank, scheme): rank, mask, joints, median eta, ok, above peak, the bands."""
    out = []
    for rank, entry in entries:
        cells = [
            escape(rank),
            f"<code>{escape(entry['scheme'])}</code>",
            escape(entry["actuated"]),
            escape(number_text(entry["median_eta"])),
            escape(entry["ok"]),
            escape(entry["above_peak_torque"]),
        ]
        if bars:
            cells.append(_band_bar(entry, labels))
        cells += [escape(count) for count in entry["bands"]]
        cells.append(escape(entry["trajectories"] - entry["ok"]))
        out.append("<tr><td>" + "</td><td>".join(cells) + "</td></tr>")
    return "".join(out)


def schemes_table(
    entries: list[tuple[int, dict]], labels: list[str], table_id: str, unit: str, trajectories: int, bars: bool
) -> str:
    """A table of schemes.

    Args:
        entries: (rank by median eta, ``schemes.csv`` row) pairs, in the order shown.
        labels: the eta bands' labels, lowest first.
        table_id: the table's ``id``.
        unit: eta's unit, for the header.
        trajectories: the study's trajectories per scheme, for the header.
        bars: with a stacked bar of the bands (the best table; thousands of them would weigh).

    Returns:
        A ``<table>`` element.
    """
    head = ["rank", "mask", "actuated joints", f"median eta [{unit}]", f"ok (of {trajectories})", "above a peak torque"]
    head += ["bands"] if bars else []
    head += [f"eta {label}" for label in labels] + ["not ok"]
    return (
        f'<table id="{escape(table_id)}"><thead><tr>'
        + "".join(f"<th>{escape(h)}</th>" for h in head)
        + f"</tr></thead><tbody>{_rows(entries, labels, bars)}</tbody></table>"
    )


def _bands_table(schemes: list[dict], best: list[dict], labels: list[str]) -> str:
    """The paths per band, over every scheme and over the best ones."""
    every, every_failed = band_totals(schemes, len(labels))
    top, top_failed = band_totals(best, len(labels))
    rows = [(f"eta {label}", _colour(k), every[k], top[k]) for k, label in enumerate(labels)]
    rows.append(("not ok (closure failure, branch jump, singular...)", NOT_OK_COLOUR, every_failed, top_failed))
    body = "".join(
        f'<tr><td><span class="swatch" style="background:{colour}"></span>{escape(text)}</td>'
        f"<td>{a}</td><td>{b}</td></tr>"
        for text, colour, a, b in rows
    )
    return (
        f'<table id="bands"><thead><tr><th>band</th><th>paths of every scheme ({len(schemes)})</th>'
        f"<th>paths of the best {len(best)}</th></tr></thead><tbody>{body}</tbody></table>"
    )


def _settings_table(summary: dict, source: str) -> str:
    """Every entry of summary.json but the best five (the tables show them), and the source."""
    items = {"results": source, **{k: v for k, v in summary.items() if k != "best"}}
    text = {k: json.dumps(v) if isinstance(v, (dict, list)) else number_text(v) for k, v in items.items()}
    rows = "".join(
        f"<tr><th>{escape(k)}</th><td>{escape(text[k])}</td></tr>"
        for k, v in items.items()
        if v is not None and v != ""
    )
    return f'<table id="settings">{rows}</table>'


_PAIR_CSS = """
.bandbar{display:flex;width:150px;height:12px;border-radius:2px;overflow:hidden;background:#f0f0f0;margin-top:3px}
.bandbar i{display:block;height:100%}
.swatch{display:inline-block;width:12px;height:12px;margin-right:6px;vertical-align:-1px;border-radius:2px}
img.figure{max-width:100%;height:auto;display:block;border:1px solid var(--line);border-radius:6px}
.search{margin:6px 0;display:flex;gap:10px;align-items:center;font-size:13.5px}
.search input{flex:0 1 420px;font:inherit;padding:5px 8px;border:1px solid var(--line);border-radius:6px}
#schemes td:nth-child(2),#best td:nth-child(2){white-space:nowrap}
#schemes td:nth-child(3),#best td:nth-child(3){min-width:260px}
"""

# Filters the table of every scheme as the user types: a row stays when each word of the search
# is in its mask or its joint names. The keys are read once: 3003 rows filter at every key press.
_SCRIPT = """
(function () {
  var input = document.getElementById("search"), shown = document.getElementById("shown");
  var rows = Array.prototype.slice.call(document.getElementById("schemes").tBodies[0].rows);
  var keys = rows.map(function (row) {
    return (row.cells[1].textContent + " " + row.cells[2].textContent).toLowerCase();
  });
  input.addEventListener("input", function () {
    var words = input.value.toLowerCase().split(/\\s+/).filter(Boolean), count = 0;
    rows.forEach(function (row, i) {
      var hit = words.every(function (word) { return keys[i].indexOf(word) >= 0; });
      row.style.display = hit ? "" : "none";
      count += hit ? 1 : 0;
    });
    shown.textContent = count;
  });
})();
"""


def build_pair_report(results: PairStudyResults, best: int = BEST) -> str:
    """The report page of a described robot's study.

    Args:
        results: the study's files, read back (:class:`PairStudyResults`).
        best: the schemes in the best table.

    Returns:
        A complete HTML document with no external resource.
    """
    summary = results.summary
    labels = band_labels(tuple(summary["eta_bands"]))
    unit = eta_unit(str(summary["eta_variant"]))
    order = ranked(results.schemes)
    entries = list(enumerate(order, start=1))
    top = order[:best]
    name, trajectories = summary["name"], summary["trajectories"]
    wall = number_text(float(summary["wall_time_s"]), 3)
    headline = (
        f"{trajectories} trajectories per scheme, {len(order)} admissible schemes, mode {summary['mode']} "
        f"({summary['mode_reason']}), eta {summary['eta_variant']}; wall time {wall} s"
    )
    ok_anywhere = sum(s["ok"] > 0 for s in order)
    first = order[0] if order else None
    workers = summary.get("workers")
    cards = [
        (
            first["scheme"] if first else "-",
            (
                f"lowest median eta, {number_text(first['median_eta'])} {unit} (ok on {first['ok']} of "
                f"{first['trajectories']}): {first['actuated']}"
            )
            if first
            else "no scheme",
        ),
        (f"{ok_anywhere} of {len(order)}", "schemes ok on at least one trajectory"),
        (
            f"{summary.get('not_ok', '?')} of {summary.get('rows', '?')}",
            "(trajectory, scheme) paths not ok: a closure failure, a branch jump, singular on the shared motion",
        ),
        (
            f"{wall} s",
            f"wall time, {workers} worker{'' if workers == 1 else 's'} ({summary.get('workers_why', '?')})"
            if workers is not None
            else "wall time",
        ),
    ]
    # the placeholder's example: a joint of this robot, so that it works when typed
    example = f"mask or joint names, e.g. {first['actuated'].split()[0]}" if first and first["actuated"] else "mask"
    band_legend = [(f"eta {label}", _colour(k)) for k, label in enumerate(labels)] + [("not ok", NOT_OK_COLOUR)]
    picture = base64.b64encode(results.distribution_png).decode("ascii")
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>nao-coop: {escape(name)}'s actuation-scheme study</title>",
        f"<style>{CSS}{_PAIR_CSS}</style></head><body>",
        f"<header><h1>Actuation schemes of {escape(name)}: the study</h1>",
        f"<p>The power loss eta of every admissible scheme over random trajectories: {escape(headline)}</p>"
        "</header><main>",
        '<div class="cards">'
        + "".join(f'<div class="card"><b>{escape(a)}</b><span>{escape(b)}</span></div>' for a, b in cards)
        + "</div>",
        "<h2>The schemes' median eta</h2>",
        f'<p class="note">A histogram of every scheme\'s median eta over its trajectories ok [{escape(unit)}], '
        f"log bins; the dashed line: the best {BEST} (the study's eta_distribution.png).</p>",
        f'<img class="figure" alt="histogram of the schemes\' median eta" src="data:image/png;base64,{picture}">',
        f"<h2>The best {len(top)} schemes</h2>",
        '<p class="note">By median eta over the trajectories on which the scheme is ok (a scheme ok on few '
        "trajectories has a median of few); each bar: the scheme's trajectories per band of eta, and not ok.</p>",
        legend(band_legend),
        '<div class="scroll">'
        + schemes_table(entries[:best], labels, "best", unit, trajectories, bars=True)
        + "</div>",
        "<h2>The bands of eta</h2>",
        f'<p class="note">The (trajectory, scheme) paths in each band of the description\'s eta_bands [{escape(unit)}].'
        "</p>",
        _bands_table(order, top, labels),
        f"<h2>Every scheme ({len(order)})</h2>",
        f'<div class="search"><input id="search" type="search" placeholder="{escape(example)}" '
        'aria-label="filter the schemes by mask or joint names">'
        f'<span><b id="shown">{len(order)}</b> of {len(order)} shown</span></div>',
        '<p class="note">Type part of a mask or of joint names: a scheme stays when each word is in its mask or '
        "its joints. Ranked by median eta; n/a: never ok.</p>",
        '<div class="scroll">' + schemes_table(entries, labels, "schemes", unit, trajectories, bars=False) + "</div>",
        "<h2>Settings</h2>",
        _settings_table(summary, results.source),
        "<footer>Written by <code>nao-coop --robot R report</code> from the files of "
        "<code>nao-coop --robot R study --out</code>; self-contained: no network needed.</footer>",
        "</main>",
        f"<script>{_SCRIPT}</script>",
        "</body></html>",
    ]
    return "\n".join(parts)
