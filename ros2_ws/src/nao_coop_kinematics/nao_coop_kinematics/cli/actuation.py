"""``nao-coop schemes --actuated K`` for K = 5..10 (K = 4 is the existing Table 2 census).

Called from the ``schemes`` command of :mod:`cli` (it adds ``--actuated``); the census
itself is :mod:`actuation_census`.
"""

from __future__ import annotations

import csv
import io
import json

from nao_coop_kinematics.analysis.actuation_census import actuated_census, actuated_records, actuated_totals
from nao_coop_kinematics.analysis.census import census, sample_closed_configurations
from nao_coop_kinematics.schemes import all_schemes


def actuated_scheme_records(config, model, k: int, samples: int, seed: int) -> list[dict]:
    """The census of the C(10, k) sets of k motors over ``samples`` random objects (seed ``seed``)."""
    configurations = sample_closed_configurations(model, config.lower_mdh, config.upper_mdh, samples, seed)
    minimal = {v.scheme for v in census(configurations, all_schemes()) if v.admissible}
    return actuated_records(actuated_census(configurations, k), minimal)


def format_actuated(records: list[dict], fmt: str, k: int, samples: int, seed: int) -> str:
    """The records as a table (with totals), JSON or CSV."""
    if fmt == "json":
        return json.dumps(records, indent=1) + "\n"
    if fmt == "csv":
        out = io.StringIO()
        writer = csv.DictWriter(out, fieldnames=list(records[0]))
        writer.writeheader()
        for record in records:
            writer.writerow({**record, "actuated": " ".join(map(str, record["actuated"]))})
        return out.getvalue()
    lines = [f"{'class':>5}  mask         actuated{'':{max(0, 3 * k - 7)}}  adm  coop  min_sigma  minimal  reason"]
    for r in records:
        lines.append(
            f"{r['mirror_class']:5d}  {r['mask']}  {str(r['actuated']):{max(8, 3 * k + 1)}s}  "
            f"{'yes' if r['admissible'] else 'no ':3s}  {'yes' if r['cooperative'] else 'no ':4s}  "
            f"{r['min_sigma']:9.3g}  {r['minimal_admissible']:7d}  {r['reason'] or ''}"
        )
    t = actuated_totals(records)
    reasons = ", ".join(f"{n} {reason}" for reason, n in t["reasons"].items())
    lines.append(
        f"\n{t['sets']} sets of {k} motors in {t['mirror_classes']} mirror classes: {t['admissible']} "
        f"admissible ({t['admissible_classes']} classes), {t['inadmissible']} inadmissible"
        f"{' (' + reasons + ')' if reasons else ''}; checked over {samples} random closed "
        f"configurations (seed {seed}); 'minimal': admissible 4-motor schemes contained"
    )
    return "\n".join(lines) + "\n"
