"""Writing a rosbag2 directory: one MCAP file and metadata.yaml (see bag_format)."""

from __future__ import annotations

import pathlib

from mcap.writer import CompressionType, Writer

from nao_coop_dynamics.bags.format import dump_metadata, dump_qos, message_definition, metadata


class BagError(OSError):
    """A bag that cannot be written (path, permissions, disk)."""


class BagWriter:
    def __init__(self, directory: str | pathlib.Path):
        self.directory = pathlib.Path(directory)
        if self.directory.exists() and any(self.directory.iterdir()):
            raise BagError(f"bag directory {self.directory} exists and is not empty")
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            self.file_name = f"{self.directory.name}_0.mcap"
            self.stream = open(self.directory / self.file_name, "wb")
        except OSError as error:
            raise BagError(f"cannot write the bag at {self.directory}: {error.strerror or error}") from None
        # chunks are closed by flush() (the recorder calls it periodically): what a killed
        # recorder loses is the unflushed chunk
        self.writer = Writer(self.stream, chunk_size=4 * 1024 * 1024, compression=CompressionType.NONE)
        self.writer.start(profile="ros2", library="nao-coop")
        self.schemas: dict[str, int] = {}
        self.topics: list[dict] = []
        self.channels: dict[str, int] = {}
        self.counts: dict[str, int] = {}
        self.start_ns: int | None = None
        self.end_ns = 0
        self.closed = False

    def add_topic(
        self, name: str, type_name: str, qos: list[dict], type_hash: str, definition: str | None = None
    ) -> int:
        """A topic; ``definition``: the type's as the data was recorded (a copied bag's), else the installed one."""
        if name in self.channels:
            return self.channels[name]
        if type_name not in self.schemas:
            text = message_definition(type_name) if definition is None else definition
            self.schemas[type_name] = self.writer.register_schema(
                name=type_name, encoding="ros2msg", data=text.encode()
            )
        channel = self.writer.register_channel(
            topic=name,
            message_encoding="cdr",
            schema_id=self.schemas[type_name],
            metadata={"offered_qos_profiles": dump_qos(qos), "topic_type_hash": type_hash},
        )
        self.channels[name] = channel
        self.counts[name] = 0
        self.topics.append({"name": name, "type": type_name, "qos": qos, "hash": type_hash})
        return channel

    def write(self, topic: str, log_ns: int, data: bytes) -> None:
        try:
            self.writer.add_message(
                self.channels[topic], log_time=log_ns, data=data, publish_time=log_ns, sequence=self.counts[topic]
            )
        except OSError as error:
            raise BagError(f"cannot write to {self.directory}: {error.strerror or error}") from None
        self.counts[topic] += 1
        self.start_ns = log_ns if self.start_ns is None else min(self.start_ns, log_ns)
        self.end_ns = max(self.end_ns, log_ns)

    def flush(self) -> None:
        try:
            self.writer.flush()
        except OSError as error:
            raise BagError(f"cannot write to {self.directory}: {error.strerror or error}") from None

    def metadata(self, custom: dict[str, str] | None = None) -> dict:
        start = self.start_ns or 0
        return metadata(self.file_name, self.topics, self.counts, start, max(self.end_ns, start), custom)

    def close(self, custom: dict[str, str] | None = None) -> pathlib.Path:
        """Finish the MCAP (summary, the rosbag2 metadata record) and write metadata.yaml."""
        if self.closed:
            return self.directory
        self.closed = True
        info = self.metadata(custom)
        text = dump_metadata(info)
        # rosbag2 keeps a copy of its metadata inside the MCAP file too
        self.writer.add_metadata("rosbag2", {"serialized_metadata": text})
        self.writer.finish()
        self.stream.close()
        (self.directory / "metadata.yaml").write_text(text)
        return self.directory
