"""The small MCAP writer against the `mcap` library: its readers, its writer's content, the spec's CRCs."""

import io
import struct
import zlib

import pytest
from mcap.reader import make_reader
from mcap.records import Footer, Message
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, Writer

from bench.mcap_chunk_writer import MAGIC, McapChunkWriter
from methods.errors import ConfigError

TOPICS = ("/a", "/b", "/c")


def _messages(n=900):
    """(channel id, log time [ns], data): times that repeat and step back, sizes from 0 to 400 bytes."""
    out = []
    for k in range(n):
        channel = 1 + (k * 7) % len(TOPICS)
        time_ns = 1_767_323_045 * 10**9 + (k // 3) * 80_000_000 - (5 if k % 11 == 0 else 0)
        out.append((channel, time_ns, (b'{"k":%d,"pad":"' % k) + b"x" * (k % 400) + b'"}'))
    return out


def _write_mine(stream, messages, *, chunk_size=2048, compression="zstd", flush_every=0):
    writer = McapChunkWriter(stream, chunk_size=chunk_size, compression=compression)
    schema = writer.register_schema("bench.Thing", "jsonschema", b'{"type":"object"}')
    for topic in TOPICS:
        writer.register_channel(topic, "json", schema)
    for k, (channel, time_ns, data) in enumerate(messages):
        writer.add_message(channel, time_ns, data)
        if flush_every and k % flush_every == 0:
            writer.flush()
    writer.finish()
    return writer


def _write_library(stream, messages, *, chunk_size=2048):
    writer = Writer(stream, chunk_size=chunk_size, compression=CompressionType.ZSTD)
    writer.start(profile="", library="lf-transport-bench")
    schema = writer.register_schema("bench.Thing", "jsonschema", b'{"type":"object"}')
    for topic in TOPICS:
        writer.register_channel(topic, "json", schema)
    for channel, time_ns, data in messages:
        writer.add_message(channel, time_ns, data, time_ns)
    writer.finish()


def _read_all(data: bytes, *, log_time_order: bool):
    reader = make_reader(io.BytesIO(data))
    return [(c.topic, s.name, m.log_time, m.publish_time, m.sequence, m.data)
            for s, c, m in reader.iter_messages(log_time_order=log_time_order)]


@pytest.mark.parametrize("compression", ["zstd", "none"])
def test_indexed_reader_reads_what_the_library_writer_would_have_written(compression):
    messages = _messages()
    mine, library = io.BytesIO(), io.BytesIO()
    _write_mine(mine, messages, compression=compression, flush_every=97)
    _write_library(library, messages)
    for order in (False, True):
        assert _read_all(mine.getvalue(), log_time_order=order) == _read_all(library.getvalue(), log_time_order=order)
    ours = make_reader(io.BytesIO(mine.getvalue())).get_summary()
    theirs = make_reader(io.BytesIO(library.getvalue())).get_summary()
    assert ours is not None and theirs is not None
    for field in ("message_count", "schema_count", "channel_count", "message_start_time", "message_end_time",
                  "channel_message_counts"):
        assert getattr(ours.statistics, field) == getattr(theirs.statistics, field), field
    assert ours.statistics.chunk_count == len(ours.chunk_indexes) > 10
    assert {c.topic for c in ours.channels.values()} == set(TOPICS)
    assert {i.compression for i in ours.chunk_indexes} == {"" if compression == "none" else "zstd"}


def test_streaming_reader_checks_every_chunk_crc_and_reaches_the_footer():
    stream = io.BytesIO()
    _write_mine(stream, _messages(), flush_every=50)
    records = list(StreamReader(io.BytesIO(stream.getvalue()), validate_crcs=True).records)
    assert isinstance(records[-1], Footer)
    kinds = [type(r).__name__ for r in records]
    assert kinds[:6] == ["Header", "Schema", "Channel", "Channel", "Channel", "Message"]  # all in the first chunk
    header_length = struct.unpack_from("<Q", stream.getvalue(), len(MAGIC) + 1)[0]
    assert stream.getvalue()[len(MAGIC) + 9 + header_length] == 0x06  # compressed with it, as the library does
    assert [(m.channel_id, m.log_time, m.data) for m in records if isinstance(m, Message)] == _messages()


def test_summary_crc_and_offsets_follow_the_spec():
    data = io.BytesIO()
    _write_mine(data, _messages())
    raw = data.getvalue()
    assert raw.startswith(MAGIC) and raw.endswith(MAGIC)
    footer_at = len(raw) - len(MAGIC) - (9 + 20)
    opcode, length, summary_start, summary_offset_start, crc = struct.unpack_from("<BQQQI", raw, footer_at)
    assert (opcode, length) == (0x02, 20)
    assert crc == zlib.crc32(raw[summary_start:footer_at + 9 + 16])
    # every summary offset points at a group of records of its opcode
    at = summary_offset_start
    groups = []
    while at < footer_at:
        op, _, group_op, start, group_length = struct.unpack_from("<BQBQQ", raw, at)
        assert op == 0x0E and raw[start] == group_op
        groups.append(group_op)
        at += 9 + 17
    assert groups == [0x03, 0x04, 0x0B, 0x08]


def test_message_indexes_point_at_each_message_in_its_chunk():
    stream = io.BytesIO()
    _write_mine(stream, _messages(300), chunk_size=1000)
    raw = stream.getvalue()
    summary = make_reader(io.BytesIO(raw)).get_summary()
    seen = 0
    for chunk in summary.chunk_indexes:
        assert raw[chunk.chunk_start_offset] == 0x06
        assert sum(1 for _ in chunk.message_index_offsets) >= 1
        for channel, offset in chunk.message_index_offsets.items():
            op, _, index_channel, n = struct.unpack_from("<BQHI", raw, offset)
            assert (op, index_channel) == (0x07, channel)
            seen += n // 16
    assert seen == 300


def test_an_empty_log_is_valid_and_finish_twice_writes_once():
    stream = io.BytesIO()
    writer = McapChunkWriter(stream, chunk_size=4096)
    writer.flush()
    writer.finish()
    size = len(stream.getvalue())
    writer.finish()
    assert len(stream.getvalue()) == size
    summary = make_reader(io.BytesIO(stream.getvalue())).get_summary()
    assert summary.statistics.message_count == 0 and not summary.chunk_indexes


def test_a_flushed_prefix_is_a_log_a_streaming_reader_reads_up_to_the_cut():
    stream = io.BytesIO()
    writer = McapChunkWriter(stream, chunk_size=1 << 20)
    writer.register_channel("/a", "json", 0)
    for k in range(10):
        writer.add_message(1, k, b"{}")
    writer.flush()
    writer.add_message(1, 99, b"{}")  # not flushed: a killed process loses it
    prefix = stream.getvalue()
    messages = []
    with pytest.raises(Exception):  # noqa: B017 - the library's own error for a cut file
        for record in StreamReader(io.BytesIO(prefix)).records:
            if isinstance(record, Message):
                messages.append(record.log_time)
    assert messages == list(range(10))


def test_bad_compression_names_its_key():
    with pytest.raises(ConfigError, match="compression"):
        McapChunkWriter(io.BytesIO(), chunk_size=1024, compression="lz4")
