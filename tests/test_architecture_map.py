"""docs/architecture.md maps every module: per package, per room, a table of module -> what it holds.

A module on disk that the map misses, and a module the map names that does not exist, both fail.
The map's layout: ``## `package` ...`` headings, then ``### top level`` or ``### `room/` ...`` (a
nested room ``### `sim/mujoco/` ...``), then table rows whose first cell is ``` `module.py` ```.
"""

from __future__ import annotations

import pathlib
import re

REPO = pathlib.Path(__file__).resolve().parents[1]
SRC = REPO / "ros2_ws" / "src"
MAP = REPO / "docs" / "architecture.md"
PACKAGES = ("nao_coop_kinematics", "nao_coop_dynamics")

PACKAGE_HEADING = re.compile(r"^## `(nao_coop_\w+)`")
ROOM_HEADING = re.compile(r"^### (?:top level|`([\w/]+)/`)")
ROW = re.compile(r"^\| `([\w]+\.py)` \|")


def on_disk() -> set[str]:
    """Every module of the two Python packages but the ``__init__`` files, as package/room/module.py."""
    found = set()
    for package in PACKAGES:
        root = SRC / package / package
        found |= {f"{package}/{p.relative_to(root)}" for p in root.rglob("*.py") if p.name != "__init__.py"}
    return found


def mapped(text: str) -> tuple[set[str], list[str]]:
    """The modules the map names (package/room/module.py), and the rows found outside a room."""
    modules, stray = set(), []
    package = room = None
    for line in text.splitlines():
        if match := PACKAGE_HEADING.match(line):
            package, room = match.group(1), None
        elif line.startswith("## "):
            package = room = None
        elif match := ROOM_HEADING.match(line):
            room = match.group(1) or ""
        elif match := ROW.match(line):
            if package not in PACKAGES or room is None:
                stray.append(line)
                continue
            modules.add("/".join(part for part in (package, room, match.group(1)) if part))
    return modules, stray


def test_the_map_names_every_module_and_only_modules_that_exist():
    modules, stray = mapped(MAP.read_text())
    disk = on_disk()
    assert not stray, f"table rows outside a package's room: {stray}"
    assert not disk - modules, f"modules missing from docs/architecture.md: {sorted(disk - modules)}"
    assert not modules - disk, f"docs/architecture.md maps modules that do not exist: {sorted(modules - disk)}"


def test_every_room_has_its_heading():
    text = MAP.read_text()
    for package in PACKAGES:
        root = SRC / package / package
        for init in root.rglob("__init__.py"):
            room = init.parent.relative_to(root).as_posix()
            if room != ".":
                assert f"### `{room}/`" in text, f"docs/architecture.md has no heading for {package}/{room}/"


def test_the_map_has_its_sections():
    text = MAP.read_text()
    assert "## The import rule" in text and "## `nao_coop_native`" in text and "## `nao_coop_msgs`" in text


def test_the_map_names_every_cpp_source():
    """Each file of the compiled kernel (nao_coop_native/src) is named in its section, and only those."""
    text = MAP.read_text()
    section = text[text.index("## `nao_coop_native`") :]
    native = SRC / "nao_coop_native" / "src"
    disk = {f.name for f in native.rglob("*") if f.suffix in (".cpp", ".hpp")}
    named = set(re.findall(r"`([A-Za-z0-9_]+\.[ch]pp)`", section))
    assert not disk - named, f"C++ sources missing from docs/architecture.md: {sorted(disk - named)}"
    assert not named - disk, f"docs/architecture.md names C++ sources that do not exist: {sorted(named - disk)}"


def test_the_parser_sees_a_missing_and_an_extra_module():
    text = "## `nao_coop_kinematics`: k\n\n### top level\n\n| `schemes.py` | x |\n\n### `model/`\n\n| `nope.py` | y |\n"
    modules, stray = mapped(text)
    assert modules == {"nao_coop_kinematics/schemes.py", "nao_coop_kinematics/model/nope.py"} and not stray
    assert "nao_coop_kinematics/model/nope.py" not in on_disk()
    assert mapped("## C++\n\n| `closure.py` | z |\n")[1]  # a row outside a package is reported
