"""A log line a core asks for: its text, its severity, and the kind it is counted under on
/diagnostics (the nodes' ThrottledLog), so that a core words its events without a logger."""

from __future__ import annotations

from enum import StrEnum
from typing import NamedTuple


class Severity(StrEnum):
    INFO = "info"
    WARN = "warn"
    ERROR = "error"


class LogLine(NamedTuple):
    """One line: ``kind`` None is a plain line (not throttled, not counted); otherwise the
    line is throttled and counted under ``kind`` (INFO or WARN)."""

    text: str
    kind: str | None = None
    severity: Severity = Severity.INFO
