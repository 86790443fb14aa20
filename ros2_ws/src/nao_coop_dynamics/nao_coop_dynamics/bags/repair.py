"""Rebuilding a bag whose recorder was killed: the MCAP file lacks its summary and footer
(and metadata.yaml is missing). Every complete record up to the cut is kept; the file is
rewritten with a summary, and metadata.yaml is generated from the channels' metadata."""

from __future__ import annotations

import os
import pathlib

import yaml
from mcap.records import Channel, Message, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, Writer

from nao_coop_dynamics.bags.format import dump_metadata, metadata
from nao_coop_dynamics.bags.reader import BagFormatError, mcap_file


def salvage(path: pathlib.Path) -> tuple[dict[int, Schema], dict[int, Channel], list[Message], bool]:
    """The schemas, channels and messages readable from the start of a file; whether it was cut."""
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    messages: list[Message] = []
    cut = False
    with open(path, "rb") as stream:
        try:
            for record in StreamReader(stream, validate_crcs=True).records:
                if isinstance(record, Schema):
                    schemas[record.id] = record
                elif isinstance(record, Channel):
                    channels[record.id] = record
                elif isinstance(record, Message):
                    messages.append(record)
        except Exception:  # noqa: BLE001 - the file ends inside a record: keep what came before
            cut = True
    if not channels and not messages:
        raise BagFormatError(f"{path}: nothing readable (not an MCAP file, or cut before its first record)")
    return schemas, channels, messages, cut


def repair(directory: str | pathlib.Path) -> dict:
    """Rewrite the bag's MCAP with a summary and write metadata.yaml. Returns counts."""
    directory = pathlib.Path(directory)
    path = mcap_file(directory)
    schemas, channels, messages, cut = salvage(path)
    temporary = path.with_suffix(".repair.tmp")
    with open(temporary, "wb") as stream:
        writer = Writer(stream, compression=CompressionType.NONE)
        writer.start(profile="ros2", library="nao-coop bag repair")
        schema_ids = {sid: writer.register_schema(s.name, s.encoding, s.data) for sid, s in schemas.items()}
        channel_ids = {
            cid: writer.register_channel(c.topic, c.message_encoding, schema_ids.get(c.schema_id, 0), dict(c.metadata))
            for cid, c in channels.items()
        }
        counts: dict[str, int] = {}
        for message in messages:
            if message.channel_id not in channel_ids:
                continue
            writer.add_message(
                channel_ids[message.channel_id],
                log_time=message.log_time,
                data=message.data,
                publish_time=message.publish_time,
                sequence=message.sequence,
            )
            topic = channels[message.channel_id].topic
            counts[topic] = counts.get(topic, 0) + 1
        times = [m.log_time for m in messages] or [0]
        topics = []
        for channel in channels.values():
            try:
                qos = yaml.safe_load(channel.metadata.get("offered_qos_profiles", "")) or []
            except yaml.YAMLError:
                qos = []
            topics.append(
                {
                    "name": channel.topic,
                    "type": schemas[channel.schema_id].name if channel.schema_id in schemas else "",
                    "qos": qos,
                    "hash": channel.metadata.get("topic_type_hash", ""),
                }
            )
        info = metadata(path.name, topics, counts, min(times), max(times), {"repaired_by": "nao-coop bag repair"})
        text = dump_metadata(info)
        writer.add_metadata("rosbag2", {"serialized_metadata": text})
        writer.finish()
    os.replace(temporary, path)
    (directory / "metadata.yaml").write_text(text)
    return {"messages": sum(counts.values()), "topics": len(channels), "file_was_cut": cut}
