"""Helpers for the benchmarks: timing and writing results (bench/results/<name>.json)."""

from __future__ import annotations

import json
import pathlib
import platform
import time

RESULTS = pathlib.Path(__file__).resolve().parent / "results"


def timed(function, repeat: int) -> list[float]:
    """Wall time of each of ``repeat`` calls, in seconds."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return times


def write(name: str, result: dict) -> pathlib.Path:
    RESULTS.mkdir(exist_ok=True)
    path = RESULTS / f"{name}.json"
    result = {"benchmark": name, "machine": platform.node(), "python": platform.python_version(), **result}
    path.write_text(json.dumps(result, indent=2))
    return path
