"""The CLI tests' one way to run a command in this process (pytest's capsys captures it)."""

from __future__ import annotations

from collections.abc import Callable


def runner(main: Callable[[list[str]], int]) -> Callable[..., tuple[int, str, str]]:
    """``run(capsys, *argv)`` for ``main``: (exit code, stdout, stderr)."""

    def run(capsys, *argv: str) -> tuple[int, str, str]:
        code = main(list(argv))
        out, err = capsys.readouterr()
        return code, out, err

    return run
