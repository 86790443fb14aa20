"""Repairing a bag whose recorder was killed (bags/repair.py): every complete record before the
cut is kept, in order and byte for byte; the file gains its summary and metadata.yaml; a file
with nothing readable is one BagFormatError line."""

from __future__ import annotations

import pathlib
import shutil
import tempfile

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from rclpy.qos import QoSProfile
from rclpy.serialization import serialize_message
from std_msgs.msg import String

from nao_coop_dynamics.bags.format import qos_records
from nao_coop_dynamics.bags.reader import BagFormatError, iter_raw, mcap_file, verify
from nao_coop_dynamics.bags.repair import repair, salvage
from nao_coop_dynamics.bags.scene import type_hash
from nao_coop_dynamics.bags.writer import BagWriter

SAMPLE = pathlib.Path(__file__).resolve().parents[2] / "bags" / "sample_lockstep"
QOS = qos_records([QoSProfile(depth=10)])


def small_bag(directory: pathlib.Path, count: int) -> list[tuple[str, int, bytes]]:
    """A bag of ``count`` strings on two topics, in chunks of 4 (flushed as the recorder does)."""
    bag = BagWriter(directory)
    for topic in ("/a", "/b"):
        bag.add_topic(topic, "std_msgs/msg/String", QOS, type_hash("std_msgs/msg/String"))
    written = []
    for k in range(count):
        record = ("/a" if k % 3 else "/b", 1000 + k, serialize_message(String(data=f"message {k}")))
        bag.write(*record)
        written.append(record)
        if k % 4 == 3:
            bag.flush()
    bag.close()
    return written


@settings(max_examples=20)
@given(count=st.integers(0, 20), fraction=st.floats(0.0, 1.0))
def test_a_cut_bag_keeps_what_came_before_the_cut(count, fraction):
    with tempfile.TemporaryDirectory() as tmp:
        directory = pathlib.Path(tmp) / "killed"
        written = small_bag(directory, count)
        path = mcap_file(directory)
        data = path.read_bytes()
        path.write_bytes(data[: int(fraction * len(data))])
        (directory / "metadata.yaml").unlink()  # a killed recorder writes none
        try:
            result = repair(directory)
        except BagFormatError as error:
            assert "nothing readable" in str(error) and "\n" not in str(error)
            return
        kept = [(t, ts, d) for t, _, ts, d in iter_raw(path)]
        assert kept == written[: len(kept)]  # a prefix, in order, unchanged
        assert result["messages"] == len(kept) and result["topics"] <= 2
        contents = verify(directory)
        assert contents.messages == len(kept)
        assert {t: n for t, n in contents.metadata_counts.items() if n} == contents.counts


def test_an_uncut_bag_without_metadata_is_rebuilt_whole(tmp_path):
    directory = tmp_path / "whole"
    written = small_bag(directory, 9)
    (directory / "metadata.yaml").unlink()
    assert repair(directory) == {"messages": 9, "topics": 2, "file_was_cut": False}
    assert [(t, ts, d) for t, _, ts, d in iter_raw(mcap_file(directory))] == written
    assert verify(directory).metadata_counts == {"/a": 6, "/b": 3}
    assert "repaired_by: nao-coop bag repair" in (directory / "metadata.yaml").read_text()


def test_the_sample_cut_short_reads_again_with_its_types(tmp_path):
    directory = tmp_path / "sample"
    shutil.copytree(SAMPLE, directory)
    path = mcap_file(directory)
    path.write_bytes(path.read_bytes()[:150_000])
    (directory / "metadata.yaml").unlink()
    result = repair(directory)
    assert result["file_was_cut"] and 0 < result["messages"] < verify(SAMPLE, decode=False).messages
    contents = verify(directory)
    original = {t: ty for t, ty, _, _ in iter_raw(mcap_file(SAMPLE))}
    assert all(original[t] == ty for t, ty in contents.types.items())


def test_nothing_readable_is_one_line(tmp_path):
    (tmp_path / "text").mkdir()
    (tmp_path / "text" / "x.mcap").write_text("hello, not an mcap file")
    with pytest.raises(BagFormatError, match=r"x.mcap: nothing readable \(not an MCAP file"):
        salvage(tmp_path / "text" / "x.mcap")
    with pytest.raises(BagFormatError, match="no .mcap file"):
        repair(tmp_path)
    assert (tmp_path / "text" / "x.mcap").read_text() == "hello, not an mcap file"  # left as it was
