"""Reading and checking rosbag2 directories (metadata.yaml + MCAP): open, verify, repair.

Every problem is a :class:`BagFormatError` naming the file and what is wrong: not a bag,
a truncated file, a foreign schema or encoding, counts that disagree with the metadata.

A bag keeps each type's definition as recorded. Messages whose recorded definition is the
installed one are decoded by rclpy directly; others (a bag recorded before a message gained
fields, e.g. ControllerStatus's internal wrench) are decoded with the recorded definition
(rosbags) and copied into the installed class field by field, new fields keeping their
defaults (:class:`Decoder`).
"""

from __future__ import annotations

import hashlib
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


def iter_raw(path: pathlib.Path, with_schema: bool = False):
    """(topic, type, log_time_ns, data) of every message, checking the ros2 conventions; with
    ``with_schema``, (topic, type, log_time_ns, data, recorded definition)."""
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
                if with_schema:
                    yield channel.topic, schema.name, message.log_time, message.data, schema.data.decode()
                else:
                    yield channel.topic, schema.name, message.log_time, message.data
    except (McapError, EOFError, ValueError, OSError) as error:
        if isinstance(error, BagFormatError):
            raise
        raise BagFormatError(f"{path}: unreadable or truncated MCAP ({type(error).__name__}: {error})") from None


def _fields(definition: str) -> list[str]:
    """A definition without its comments and blank lines: what the CDR layout depends on."""
    lines = (line.split("#", 1)[0].strip() for line in definition.splitlines())
    return [line for line in lines if line]


class Decoder:
    """Installed-class messages from recorded CDR data and the recorded definition (see the module)."""

    def __init__(self):
        self.classes: dict[str, object] = {}
        self.current: dict[tuple[str, str], bool] = {}  # (type, definition): the installed one
        self.store = None

    def __call__(self, type_name: str, definition: str, data: bytes):
        from rclpy.serialization import deserialize_message

        cls = self.classes.get(type_name) or self.classes.setdefault(type_name, message_class(type_name))
        if self.is_current(type_name, definition):
            return deserialize_message(data, cls)
        return self._convert(self._recorded(type_name, definition, data), cls())

    def is_current(self, type_name: str, definition: str) -> bool:
        """The recorded definition lays the data out as the installed one does."""
        key = (type_name, definition)
        if key not in self.current:
            from nao_coop_dynamics.bags.format import message_definition

            try:
                self.current[key] = _fields(message_definition(type_name)) == _fields(definition)
            except OSError:  # no installed .msg file to compare with: trust rclpy
                self.current[key] = True
        return self.current[key]

    def _recorded(self, type_name: str, definition: str, data: bytes):
        from rosbags.typesys import Stores, get_types_from_msg, get_typestore

        if self.store is None:
            self.store = get_typestore(Stores.EMPTY)
        # the recorded definition under a name of its own (its dependencies keep theirs: only
        # a type whose definition changed takes this path, one per definition)
        name = f"recorded_{hashlib.sha1(definition.encode()).hexdigest()[:12]}/msg/{type_name.rsplit('/', 1)[-1]}"
        if name not in self.store.types:
            types = get_types_from_msg(definition, type_name)
            renamed = {(name if t == type_name else t): v for t, v in types.items()}
            self.store.register({t: v for t, v in renamed.items() if t not in self.store.types})
        return self.store.deserialize_cdr(data, name)

    def _convert(self, recorded, target):
        for name in target.get_fields_and_field_types():
            if not hasattr(recorded, name):
                continue  # a name the recording did not have: its default
            value = getattr(recorded, name)
            current = getattr(target, name)
            if hasattr(value, "__msgtype__"):
                value = self._convert(value, type(current)())
            elif isinstance(value, list) and value and hasattr(value[0], "__msgtype__"):
                value = [self._convert(v, self._element_class(target, name)()) for v in value]
            elif hasattr(value, "tolist"):
                value = value.tolist()
            setattr(target, name, value)
        return target

    @staticmethod
    def _element_class(target, field: str):
        type_text = target.get_fields_and_field_types()[field]  # e.g. sequence<nao_coop_msgs/SchemeInfo>
        inner = type_text.split("<", 1)[1].split(",")[0].rstrip(">")
        package, name = inner.split("/")
        return message_class(f"{package}/msg/{name}")


def verify(directory: str | pathlib.Path, decode: bool = True) -> BagContents:
    """Open the bag, check metadata against the file, decode every message (rclpy), and open
    it with rosbags too. Returns what was found; raises BagFormatError on any mismatch."""
    directory = pathlib.Path(directory)
    path = mcap_file(directory)
    info = read_metadata(directory)
    contents = BagContents(directory=directory, mcap=path)
    contents.metadata_counts = {
        t["topic_metadata"]["name"]: int(t["message_count"]) for t in info["topics_with_message_count"]
    }
    decoder = Decoder()
    for topic, type_name, _, data, definition in iter_raw(path, with_schema=True):
        contents.types[topic] = type_name
        contents.counts[topic] = contents.counts.get(topic, 0) + 1
        contents.messages += 1
        if decode:
            try:
                decoder(type_name, definition, data)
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
    path = mcap_file(pathlib.Path(directory))
    records = [r for r in iter_raw(path, with_schema=True) if topics is None or r[0] in topics]
    records.sort(key=lambda r: r[2])
    decoder = Decoder()
    for topic, type_name, log_time, data, definition in records:
        yield topic, log_time, decoder(type_name, definition, data)


def upgraded(records):
    """(topic, type, log_time_ns, data) from ``iter_raw(path, with_schema=True)``'s records, the data
    of an older definition re-encoded for the installed one (for publishing it as recorded)."""
    from rclpy.serialization import serialize_message

    decoder = Decoder()
    for topic, type_name, log_time, data, definition in records:
        decoded = None if decoder.is_current(type_name, definition) else decoder(type_name, definition, data)
        yield topic, type_name, log_time, data if decoded is None else serialize_message(decoded)
