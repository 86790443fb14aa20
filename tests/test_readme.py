"""The README's list of interfaces is the interfaces nao_coop_msgs defines (msg/ and srv/)."""

from __future__ import annotations

import pathlib
import re

REPO = pathlib.Path(__file__).resolve().parents[1]
MSGS = REPO / "ros2_ws" / "src" / "nao_coop_msgs"
ROW = "| `ros2_ws/src/nao_coop_msgs` |"


def listed(readme: str) -> dict[str, set[str]]:
    """The README's interfaces by kind, from its layout table's row of nao_coop_msgs."""
    (row,) = [line for line in readme.splitlines() if line.startswith(ROW)]
    messages = re.search(r"messages ([^;|]*)", row)
    services = re.search(r"services ([^;|]*)", row)
    assert messages and services, f"the README's row of nao_coop_msgs names no messages or services: {row}"
    return {kind: set(re.findall(r"`(\w+)`", found.group(1))) for kind, found in (("msg", messages), ("srv", services))}


def test_the_readme_lists_every_interface_and_only_those():
    defined = {kind: {p.stem for p in (MSGS / kind).iterdir() if p.suffix == f".{kind}"} for kind in ("msg", "srv")}
    assert defined["msg"] and defined["srv"]
    assert listed((REPO / "README.md").read_text()) == defined


def test_the_check_sees_a_missing_interface():
    row = f"{ROW} interfaces: messages `A`, `B`; services `C` |"
    assert listed(row) == {"msg": {"A", "B"}, "srv": {"C"}}
