"""The rosbag2 (MCAP storage) format: message definitions, QoS and metadata.yaml. Pure,
but for :func:`message_definition`, which reads the installed ``.msg`` files.

What rosbag2 (Jazzy) writes and ``ros2 bag info/play`` read: an MCAP file with profile
``ros2``, one ``ros2msg`` schema per type (the type's definition followed by each dependency
as ``=====...\\nMSG: pkg/Type\\n<definition>``), ``cdr`` messages, channel metadata
``offered_qos_profiles`` (YAML) and ``topic_type_hash``, and a ``metadata.yaml`` beside it
(``rosbag2_bagfile_information``, version 9).
"""

from __future__ import annotations

import pathlib
import re

import yaml

SEPARATOR = "=" * 80
PRIMITIVES = {
    "bool",
    "byte",
    "char",
    "float32",
    "float64",
    "int8",
    "uint8",
    "int16",
    "uint16",
    "int32",
    "uint32",
    "int64",
    "uint64",
    "string",
    "wstring",
}
INFINITE = {"sec": 9223372036, "nsec": 854775807}  # rmw's infinite duration, as rosbag2 writes it
_HISTORY = {0: "system_default", 1: "keep_last", 2: "keep_all", 3: "unknown"}
_RELIABILITY = {0: "system_default", 1: "reliable", 2: "best_effort", 3: "unknown", 4: "best_available"}
_DURABILITY = {0: "system_default", 1: "transient_local", 2: "volatile", 3: "unknown", 4: "best_available"}
_LIVELINESS = {0: "system_default", 1: "automatic", 3: "manual_by_topic", 4: "unknown", 5: "best_available"}


def _share_dirs() -> list[pathlib.Path]:
    import os

    return [pathlib.Path(p) / "share" for p in os.environ.get("AMENT_PREFIX_PATH", "").split(":") if p]


def _msg_file(type_name: str) -> pathlib.Path:
    package, _, name = type_name.partition("/msg/")
    for share in _share_dirs():
        candidate = share / package / "msg" / f"{name}.msg"
        if candidate.is_file():
            return candidate
    raise FileNotFoundError(f"no .msg file for {type_name} on AMENT_PREFIX_PATH")


def field_types(definition: str, package: str) -> list[str]:
    """The message types a definition depends on directly, as pkg/msg/Type."""
    found = []
    for line in definition.splitlines():
        line = line.split("#", 1)[0].strip()
        parts = line.split()
        if len(parts) < 2 or "=" in parts[1] or (len(parts) > 2 and parts[2].startswith("=")):
            continue  # empty or a constant
        base = re.sub(r"\[[^\]]*\]$", "", parts[0])  # arrays: T[], T[N], T[<=N]
        base = re.sub(r"<=\d+$", "", base)  # bounded strings
        if base in PRIMITIVES:
            continue
        if base == "Header":
            found.append("std_msgs/msg/Header")
        elif "/" in base:
            pkg, name = base.split("/")[0], base.split("/")[-1]
            found.append(f"{pkg}/msg/{name}")
        else:
            found.append(f"{package}/msg/{base}")
    return found


def message_definition(type_name: str) -> str:
    """The ros2msg schema text of a type, dependencies included (depth first, each once)."""
    main = _msg_file(type_name).read_text()
    seen: dict[str, str] = {}

    def visit(name: str, text: str) -> None:
        for dependency in field_types(text, name.split("/")[0]):
            if dependency not in seen:
                seen[dependency] = _msg_file(dependency).read_text()
                visit(dependency, seen[dependency])

    visit(type_name, main)
    parts = [main.rstrip("\n")]
    for name, text in seen.items():
        package, _, short = name.partition("/msg/")
        parts.append(f"{SEPARATOR}\nMSG: {package}/{short}\n{text.rstrip()}")
    return "\n".join(parts) + "\n"


def _duration(value) -> dict:
    nanoseconds = getattr(value, "nanoseconds", None)
    if nanoseconds is None or nanoseconds >= 2**62:
        return dict(INFINITE)
    return {"sec": nanoseconds // 1_000_000_000, "nsec": nanoseconds % 1_000_000_000}


def qos_records(profiles) -> list[dict]:
    """rclpy QoSProfile objects as rosbag2 v9 offered_qos_profiles entries."""
    out = []
    for q in profiles:
        out.append(
            {
                "history": _HISTORY.get(int(q.history), "unknown"),
                "depth": int(q.depth),
                "reliability": _RELIABILITY.get(int(q.reliability), "unknown"),
                "durability": _DURABILITY.get(int(q.durability), "unknown"),
                "deadline": _duration(q.deadline),
                "lifespan": _duration(q.lifespan),
                "liveliness": _LIVELINESS.get(int(q.liveliness), "unknown"),
                "liveliness_lease_duration": _duration(q.liveliness_lease_duration),
                "avoid_ros_namespace_conventions": bool(q.avoid_ros_namespace_conventions),
            }
        )
    return out


def metadata(
    relative_path: str,
    topics: list[dict],
    counts: dict[str, int],
    start_ns: int,
    end_ns: int,
    custom: dict[str, str] | None = None,
) -> dict:
    """``metadata.yaml`` content (version 9). ``topics``: name, type, qos (list), hash."""
    duration = max(0, end_ns - start_ns)
    total = sum(counts.values())
    return {
        "rosbag2_bagfile_information": {
            "version": 9,
            "storage_identifier": "mcap",
            "relative_file_paths": [relative_path],
            "duration": {"nanoseconds": duration},
            "starting_time": {"nanoseconds_since_epoch": start_ns},
            "message_count": total,
            "topics_with_message_count": [
                {
                    "topic_metadata": {
                        "name": t["name"],
                        "type": t["type"],
                        "serialization_format": "cdr",
                        "offered_qos_profiles": t["qos"],
                        "type_description_hash": t["hash"],
                    },
                    "message_count": counts.get(t["name"], 0),
                }
                for t in topics
            ],
            "compression_format": "",
            "compression_mode": "",
            "files": [
                {
                    "path": relative_path,
                    "starting_time": {"nanoseconds_since_epoch": start_ns},
                    "duration": {"nanoseconds": duration},
                    "message_count": total,
                }
            ],
            "custom_data": custom or None,
            "ros_distro": "jazzy",
        }
    }


def dump_metadata(data: dict) -> str:
    return yaml.safe_dump(data, sort_keys=False)


def dump_qos(records: list[dict]) -> str:
    """The channel metadata form: a YAML string."""
    return yaml.safe_dump(records, sort_keys=False)
