"""Reading and checking rosbag2 directories (metadata.yaml + MCAP): open, verify, repair.

Every problem is a :class:`BagFormatError` naming the file and what is wrong: not a bag,
a truncated file, a foreign schema or encoding, counts that disagree with the metadata.
"""

from __future__ import annotations

import importlib
import pathlib
from dataclasses import dataclass, field

import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader


class BagFormatError(ValueError):
    pass


@dataclass
class BagContents:
    directory: pathlib.Path
    mcap: pathlib.Path
    types: dict[str, str] = field(default_factory=dict)  # topic -> type
    counts: dict[str, int] = field(default_factory=dict)
    metadata_counts: dict[str, int] = field(default_factory=dict)
    messages: int = 0


def message_class(type_name: str):
    package, kind, name = type_name.split("/")
    return getattr(importlib.import_module(f"{package}.{kind}"), name)


def mcap_file(directory: pathlib.Path) -> pathlib.Path:
    if not directory.is_dir():
        raise BagFormatError(f"{directory}: not a bag (no such directory)")
    files = sorted(directory.glob("*.mcap"))
    if not files:
        raise BagFormatError(f"{directory}: not a bag (no .mcap file)")
    if len(files) > 1:
        raise BagFormatError(f"{directory}: {len(files)} MCAP files; nao-coop writes one")
    return files[0]


def read_metadata(directory: pathlib.Path) -> dict:
    path = directory / "metadata.yaml"
    if not path.is_file():
        raise BagFormatError(f"{path}: missing (run `nao-coop bag repair {directory}`)")
    try:
        data = yaml.safe_load(path.read_text())
        info = data["rosbag2_bagfile_information"]
        info["topics_with_message_count"]
    except (yaml.YAMLError, KeyError, TypeError) as error:
        raise BagFormatError(f"{path}: not rosbag2 metadata ({error})") from None
    return info


def iter_raw(path: pathlib.Path):
    """(topic, type, log_time_ns, data) of every message, checking the ros2 conventions."""
    try:
        with open(path, "rb") as stream:
            reader = make_reader(stream)
            header = reader.get_header()
            if header.profile != "ros2":
                raise BagFormatError(f"{path}: MCAP profile {header.profile!r}, not ros2")
            for schema, channel, message in reader.iter_messages(log_time_order=False):
                if schema is None or schema.encoding != "ros2msg":
                    raise BagFormatError(
                        f"{path}: topic {channel.topic} has a foreign schema "
                        f"({schema.encoding if schema else 'none'}), not ros2msg"
                    )
                if channel.message_encoding != "cdr":
                    raise BagFormatError(f"{path}: topic {channel.topic} is {channel.message_encoding}, not cdr")
                yield channel.topic, schema.name, message.log_time, message.data
    except (McapError, EOFError, ValueError, OSError) as error:
        if isinstance(error, BagFormatError):
            raise
        raise BagFormatError(f"{path}: unreadable or truncated MCAP ({type(error).__name__}: {error})") from None


def verify(directory: str | pathlib.Path, decode: bool = True) -> BagContents:
    """Open the bag, check metadata against the file, decode every message (rclpy), and open
    it with rosbags too. Returns what was found; raises BagFormatError on any mismatch."""
    from rclpy.serialization import deserialize_message

    directory = pathlib.Path(directory)
    path = mcap_file(directory)
    info = read_metadata(directory)
    contents = BagContents(directory=directory, mcap=path)
    contents.metadata_counts = {
        t["topic_metadata"]["name"]: int(t["message_count"]) for t in info["topics_with_message_count"]
    }
    classes: dict[str, object] = {}
    for topic, type_name, _, data in iter_raw(path):
        contents.types[topic] = type_name
        contents.counts[topic] = contents.counts.get(topic, 0) + 1
        contents.messages += 1
        if decode:
            cls = classes.get(type_name) or classes.setdefault(type_name, message_class(type_name))
            try:
                deserialize_message(data, cls)
            except Exception as error:  # noqa: BLE001 - any decode failure is the bag's
                raise BagFormatError(f"{path}: a {type_name} message on {topic} does not decode ({error})") from None
    for topic, count in contents.metadata_counts.items():
        if contents.counts.get(topic, 0) != count:
            raise BagFormatError(
                f"{directory}/metadata.yaml: {topic} has {count} messages, the MCAP file "
                f"{contents.counts.get(topic, 0)}"
            )
    _open_with_rosbags(directory)
    return contents


def _open_with_rosbags(directory: pathlib.Path) -> int:
    from rosbags.highlevel import AnyReader

    try:
        with AnyReader([directory]) as reader:
            count = 0
            for connection, _, raw in reader.messages():
                reader.deserialize(raw, connection.msgtype)
                count += 1
            return count
    except Exception as error:  # noqa: BLE001
        raise BagFormatError(f"{directory}: rosbags cannot read it ({type(error).__name__}: {error})") from None


def read_messages(directory: str | pathlib.Path, topics: set[str] | None = None):
    """(topic, log_time_ns, message) decoded with rclpy, in log-time order."""
    from rclpy.serialization import deserialize_message

    path = mcap_file(pathlib.Path(directory))
    records = [(t, ty, ts, d) for t, ty, ts, d in iter_raw(path) if topics is None or t in topics]
    records.sort(key=lambda r: r[2])
    classes: dict[str, object] = {}
    for topic, type_name, log_time, data in records:
        cls = classes.get(type_name) or classes.setdefault(type_name, message_class(type_name))
        yield topic, log_time, deserialize_message(data, cls)
