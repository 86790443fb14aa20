"""``nao-coop demo`` as the demo tests run it: in the repository, into ``tmp_path/run``."""

from __future__ import annotations

import os
import subprocess

from conftest import REPO


def demo(tmp_path, *args, extra_params: str | None = None) -> subprocess.CompletedProcess:
    """The command's result; ``extra_params``: a params file's text read after config/suite.yaml."""
    env = dict(os.environ, NAO_COOP_ROOT=str(REPO))
    if extra_params is not None:
        params = tmp_path / "extra.yaml"
        params.write_text(extra_params)
        env["NAO_COOP_EXTRA_PARAMS"] = str(params)
    return subprocess.run(
        ["nao-coop", "demo", "--out", str(tmp_path / "run"), *args],
        capture_output=True,
        text=True,
        env=env,
        cwd=REPO,
        timeout=600,
    )
