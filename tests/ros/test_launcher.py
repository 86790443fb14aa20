"""``nao-coop run`` (tools/launcher.py): the executable ``ros2 run`` would start, found through
the ament index of AMENT_PREFIX_PATH's prefixes in order, and the process replaced by it."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from nao_coop_dynamics.tools import launcher


def prefix_with(root, package=None, executables=(), others=()):
    """An install prefix whose ament index lists ``package``, with these files in lib/<package>."""
    (root / launcher.MARKER).mkdir(parents=True)
    if package is not None:
        (root / launcher.MARKER / package).write_text("")
        (root / "lib" / package).mkdir(parents=True)
        for name, script in executables:
            path = root / "lib" / package / name
            path.write_text(script)
            path.chmod(0o755)
        for name in others:  # not executable
            (root / "lib" / package / name).write_text("")
    return root


def test_launcher_finds_what_ros2_run_would(tmp_path):
    prefix_with(tmp_path / "a")
    prefix_with(tmp_path / "b", "pkg", [("node", "#!/bin/sh\n")], ["data.txt"])
    (tmp_path / "b" / "lib" / "pkg" / "subdir").mkdir()  # a directory: not offered
    path = os.pathsep.join([str(tmp_path / "a"), str(tmp_path / "b")])
    assert launcher.find_executable("pkg", "node", path) == tmp_path / "b" / "lib" / "pkg" / "node"
    assert launcher.executables("pkg", tmp_path / "b") == ["node"]
    with pytest.raises(launcher.LaunchError, match="it has: node"):
        launcher.find_executable("pkg", "data.txt", path)
    with pytest.raises(launcher.LaunchError, match="empty"):
        launcher.find_executable("pkg", "node", "")


def test_the_first_prefix_that_lists_the_package_wins(tmp_path):
    prefix_with(tmp_path / "overlay", "pkg", [("node", "#!/bin/sh\n")])
    prefix_with(tmp_path / "underlay", "pkg", [("node", "#!/bin/sh\n"), ("other", "#!/bin/sh\n")])
    path = os.pathsep.join(["", str(tmp_path / "overlay"), str(tmp_path / "underlay")])  # an empty entry skipped
    assert launcher.package_prefix("pkg", path) == tmp_path / "overlay"
    # the overlay's package hides the underlay's executables, as in ros2 run
    with pytest.raises(launcher.LaunchError, match=r"no executable 'other' in package 'pkg' \(it has: node\)"):
        launcher.find_executable("pkg", "other", path)


def test_a_package_not_found_or_without_executables_is_named(tmp_path):
    prefix_with(tmp_path / "a", "empty")
    (tmp_path / "a" / "lib" / "empty").rmdir()
    path = str(tmp_path / "a")
    with pytest.raises(launcher.LaunchError, match=r"package 'nope' not found in AMENT_PREFIX_PATH \(1 prefixes"):
        launcher.package_prefix("nope", path)
    assert launcher.executables("empty", tmp_path / "a") == []
    with pytest.raises(launcher.LaunchError, match=r"\(it has: none\)"):
        launcher.find_executable("empty", "node", path)


def test_the_process_becomes_the_node_its_arguments_and_exit_code_its_own(tmp_path):
    script = '#!/bin/sh\necho "args: $*"\nexit 7\n'
    prefix_with(tmp_path / "p", "pkg", [("node", script)])
    env = dict(os.environ, AMENT_PREFIX_PATH=str(tmp_path / "p"))
    code = (
        "from nao_coop_dynamics.tools.launcher import exec_node; exec_node('pkg', 'node', ['--ros-args', '-p', 'a:=1'])"
    )
    result = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=60)
    assert (result.returncode, result.stdout) == (7, "args: --ros-args -p a:=1\n"), result.stderr


def test_exec_node_of_a_missing_executable_raises_before_anything_runs(tmp_path, monkeypatch):
    prefix_with(tmp_path / "p", "pkg")
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(tmp_path / "p"))
    monkeypatch.setattr(launcher.os, "execv", lambda *a: pytest.fail("exec'd"))
    with pytest.raises(launcher.LaunchError, match="no executable 'node'"):
        launcher.exec_node("pkg", "node", [])
