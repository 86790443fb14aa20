"""The trajectories a study has finished, kept on disk as they finish, so that an interrupted
study (Ctrl-C, a lost machine) keeps them and ``--resume`` runs only the rest.

A store is a directory (``<out>/.partial``): ``settings.json``, what the study was asked (a
resumed study must ask the same, or it would mix two studies), and one pickle per finished
trajectory, ``<index>.pkl``, written to a temporary name and renamed: a file is whole or absent.
The study's results are deterministic per trajectory (seeded by (seed, index)), so resumed rows
are the rows an uninterrupted run gives.
"""

from __future__ import annotations

import json
import os
import pathlib
import pickle
import shutil
from typing import Any

PARTIAL = ".partial"


class StoreError(ValueError):
    """A store that cannot be resumed: the message says why."""


class JobStore:
    """The finished trajectories of one study.

    Args:
        out: the study's output directory; the store is its ``.partial`` subdirectory.
        settings: what the study was asked (JSON-serialisable); a resume must match it.
        resume: keep what an earlier run of the same study finished (else start afresh).

    Raises:
        StoreError: ``resume`` and the stored settings differ, or nothing to resume.
    """

    def __init__(self, out: pathlib.Path, settings: dict, resume: bool):
        self.directory = out / PARTIAL
        self.settings = json.loads(json.dumps(settings))  # as it reads back
        header = self.directory / "settings.json"
        if resume:
            if not header.is_file():
                raise StoreError(f"--resume: no interrupted study in {out}")
            stored = json.loads(header.read_text())
            if stored != self.settings:
                changed = sorted(k for k in set(stored) | set(self.settings) if stored.get(k) != self.settings.get(k))
                raise StoreError(f"--resume: the study in {out} was run with other {', '.join(changed)}")
        else:
            shutil.rmtree(self.directory, ignore_errors=True)
            self.directory.mkdir(parents=True)
            header.write_text(json.dumps(self.settings, indent=1))

    def done(self) -> dict[int, Any]:
        """The finished trajectories' results, by index."""
        found = {}
        for path in self.directory.glob("*.pkl"):
            if path.stem.isdigit():
                found[int(path.stem)] = pickle.loads(path.read_bytes())
        return found

    def save(self, index: int, result: Any) -> None:
        """Keep one finished trajectory's result (whole or not at all)."""
        temporary = self.directory / f"{index}.tmp"
        temporary.write_bytes(pickle.dumps(result))
        os.replace(temporary, self.directory / f"{index}.pkl")

    def finish(self) -> None:
        """The study's files are written: the store is no longer needed."""
        shutil.rmtree(self.directory, ignore_errors=True)
