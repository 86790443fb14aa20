#!/usr/bin/env python3
"""Write requirements.txt: every distribution pip installed in the venv, pinned.

Not `pip freeze`: the ROS 2 wheels carry metadata of their own inner Python packages
(rclpy, std_msgs, rosidl_parser, ...) that are not distributions on PyPI, so a plain
freeze lists names that `pip install` cannot find. Only what pip itself installed
(its INSTALLER file says "pip") is listed; pip is left out.
"""

from __future__ import annotations

import importlib.metadata
import pathlib
import sys

HEADER = (
    "# Every wheel of .venv, pinned: what pip installed there (tools/freeze_requirements.py;\n"
    "# regenerate with 'make freeze' after changing the venv).\n"
)


def main() -> int:
    pins = set()
    for dist in importlib.metadata.distributions():
        installer = (dist.read_text("INSTALLER") or "").strip()
        name = dist.metadata["Name"]
        if installer == "pip" and name.lower() != "pip":
            pins.add(f"{name}=={dist.version}")
    target = pathlib.Path(__file__).resolve().parents[1] / "requirements.txt"
    target.write_text(HEADER + "".join(f"{pin}\n" for pin in sorted(pins, key=str.lower)))
    print(f"freeze_requirements: {len(pins)} pins written to {target}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
