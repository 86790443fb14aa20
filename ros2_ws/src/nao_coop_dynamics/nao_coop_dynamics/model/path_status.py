"""The outcome of one path of the study (trajectory.py, and the compiled kernel's paths)."""

from __future__ import annotations

from enum import StrEnum


class PathStatus(StrEnum):
    """The outcome of one path (``nao_coop_native.PathStatus`` has the same names)."""

    OK = "ok"
    CLOSURE_FAILURE = "closure_failure"  # a sample cannot be solved
    BRANCH_JUMP = "branch_jump"  # the path jumps to another closure branch
