"""A small chunked MCAP writer: what `bench.mcap_trial_sink` needs, at a fraction of the library's cost per message.

The `mcap` library's `Writer` builds a record object and packs six fields one call each for every
message; a trial writes 14 messages a control step. This writer
appends each message to the open chunk with one `struct` pack, keeps the chunk's message index as
flat lists and builds every other record once per chunk or once per file. The file it writes is a
standard MCAP file (https://mcap.dev/spec): header; chunks (zstd or uncompressed), each followed
by its message indexes, the first holding the schemas and channels as they were registered (where
the library's writer puts them too); data end; a summary (schemas, channels, statistics, chunk
indexes) with its summary offsets; footer with the summary's CRC. The tests hold it to the
library's readers (indexed and streaming, CRCs checked). Messages carry ``publish_time = log_time``
and sequence 0, as the sink always wrote them.
"""

from __future__ import annotations

import struct
import zlib
from collections.abc import Sequence
from typing import IO

import zstandard  # the mcap library's own dependency for zstd chunks

from methods.errors import check_choice

__all__ = ["MAGIC", "McapChunkWriter"]

MAGIC = b"\x89MCAP0\r\n"
_HEADER, _FOOTER, _SCHEMA, _CHANNEL, _MESSAGE, _CHUNK, _MESSAGE_INDEX, _CHUNK_INDEX = 0x01, 0x02, 0x03, 0x04, 0x05, \
    0x06, 0x07, 0x08
_STATISTICS, _SUMMARY_OFFSET, _DATA_END = 0x0B, 0x0E, 0x0F
#: A message record's opcode, record length, channel id, sequence, log time, publish time.
_MESSAGE_HEAD = struct.Struct("<BQHIQQ")
_RECORD_HEAD = struct.Struct("<BQ")


def _string(text: str) -> bytes:
    data = text.encode()
    return struct.pack("<I", len(data)) + data


def _record(opcode: int, body: bytes) -> bytes:
    return _RECORD_HEAD.pack(opcode, len(body)) + body


class McapChunkWriter:
    """Write MCAP records to ``stream``: messages gathered into chunks, indexes and a summary at `finish`.

    Args:
        stream: A binary stream opened for writing at its start (the writer counts offsets itself).
        chunk_size: Uncompressed chunk size [bytes] past which the open chunk is closed and written.
        compression: ``"zstd"`` or ``"none"`` for the chunks.
        library: The header's library string.
    """

    def __init__(self, stream: IO[bytes], *, chunk_size: int, compression: str = "zstd",
                 library: str = "lf-transport-bench") -> None:
        check_choice("compression", compression, ("zstd", "none"))
        self._stream = stream
        self._chunk_size = int(chunk_size)
        self._compression = "" if compression == "none" else compression
        if self._compression:
            # level 1: about as small as the default level 3 for these chunks, and faster
            # (`tests/benchmarks/test_bench_mcap_sink.py` times the sink)
            self._compress = zstandard.ZstdCompressor(level=1).compress
        self._offset = 0
        self._schemas: list[bytes] = []
        self._channels: list[bytes] = []
        self._chunk = bytearray()
        self._index: dict[int, list[int]] = {}  # channel id -> flat [log time, offset in chunk, ...]
        self._chunk_indexes: list[bytes] = []
        self._counts: dict[int, int] = {}
        self._start_ns: int | None = None
        self._end_ns = 0
        self._finished = False
        self._emit(MAGIC + _record(_HEADER, _string("") + _string(library)))

    def register_schema(self, name: str, encoding: str, data: bytes) -> int:
        """Add a schema record to the open chunk (and to the summary); returns its id (1, 2, ...)."""
        schema_id = len(self._schemas) + 1
        body = struct.pack("<H", schema_id) + _string(name) + _string(encoding) + struct.pack("<I", len(data)) + data
        self._schemas.append(_record(_SCHEMA, body))
        self._chunk += self._schemas[-1]
        return schema_id

    def register_channel(self, topic: str, message_encoding: str, schema_id: int) -> int:
        """Add a channel record (no metadata) to the open chunk (and to the summary); returns its id (1, 2, ...)."""
        channel_id = len(self._channels) + 1
        body = struct.pack("<HH", channel_id, schema_id) + _string(topic) + _string(message_encoding) \
            + struct.pack("<I", 0)
        self._channels.append(_record(_CHANNEL, body))
        self._chunk += self._channels[-1]
        return channel_id

    def add_message(self, channel_id: int, log_time_ns: int, data: bytes) -> None:
        """Append one message to the open chunk (``publish_time`` = ``log_time_ns`` [ns])."""
        self.add_messages(channel_id, log_time_ns, (data,))

    def add_messages(self, channel_id: int, log_time_ns: int, data: Sequence[bytes]) -> None:
        """Append several messages of one channel and one log time [ns] (the order kept)."""
        chunk = self._chunk
        index = self._index.get(channel_id)
        if index is None:
            index = self._index[channel_id] = []
        pack = _MESSAGE_HEAD.pack
        for item in data:
            index += (log_time_ns, len(chunk))
            chunk += pack(_MESSAGE, 22 + len(item), channel_id, 0, log_time_ns, log_time_ns)
            chunk += item
        if len(chunk) > self._chunk_size:
            self._close_chunk()

    def flush(self) -> None:
        """Close the open chunk (unless it is empty), write it and flush the stream."""
        self._close_chunk()
        self._stream.flush()

    def finish(self) -> None:
        """Close the last chunk and write the data end, the summary and the footer; later calls do nothing."""
        if self._finished:
            return
        self._finished = True
        self._close_chunk()
        self._emit(_record(_DATA_END, struct.pack("<I", 0)))
        summary_start = self._offset
        groups = [(_SCHEMA, b"".join(self._schemas)), (_CHANNEL, b"".join(self._channels)),
                  (_STATISTICS, _record(_STATISTICS, self._statistics())),
                  (_CHUNK_INDEX, b"".join(self._chunk_indexes))]
        summary, offsets = bytearray(), bytearray()
        for opcode, group in groups:
            if group:
                offsets += _record(_SUMMARY_OFFSET, struct.pack("<BQQ", opcode, summary_start + len(summary),
                                                                len(group)))
                summary += group
        summary_offset_start = summary_start + len(summary)
        summary += offsets
        footer = _RECORD_HEAD.pack(_FOOTER, 20) + struct.pack("<QQ", summary_start, summary_offset_start)
        crc = zlib.crc32(footer, zlib.crc32(summary))
        self._emit(bytes(summary) + footer + struct.pack("<I", crc) + MAGIC)
        self._stream.flush()

    # --- internals ---------------------------------------------------------------------------------

    def _emit(self, data: bytes) -> None:
        self._stream.write(data)
        self._offset += len(data)

    def _statistics(self) -> bytes:
        counts = b"".join(struct.pack("<HQ", c, n) for c, n in sorted(self._counts.items()))
        return struct.pack("<QHIIIIQQI", sum(self._counts.values()), len(self._schemas), len(self._channels), 0, 0,
                           len(self._chunk_indexes), self._start_ns or 0, self._end_ns, len(counts)) + counts

    def _close_chunk(self) -> None:
        if not self._chunk:
            return
        data = bytes(self._chunk)
        index, self._index, self._chunk = self._index, {}, bytearray()
        times = [t for entries in index.values() for t in entries[::2]]
        start, end = (min(times), max(times)) if times else (0, 0)  # a chunk of schemas and channels only
        if times:
            self._start_ns = start if self._start_ns is None else min(self._start_ns, start)
            self._end_ns = max(self._end_ns, end)
        records = self._compress(data) if self._compression else data
        body = struct.pack("<QQQI", start, end, len(data), zlib.crc32(data)) + _string(self._compression) \
            + struct.pack("<Q", len(records))
        chunk_start = self._offset
        self._emit(_RECORD_HEAD.pack(_CHUNK, len(body) + len(records)) + body)
        self._emit(records)
        chunk_length = self._offset - chunk_start
        offsets = bytearray()
        index_start = self._offset
        for channel_id, entries in index.items():
            offsets += struct.pack("<HQ", channel_id, self._offset)
            n = len(entries)
            self._emit(struct.pack(f"<BQHI{n}Q", _MESSAGE_INDEX, 6 + 8 * n, channel_id, 8 * n, *entries))
            self._counts[channel_id] = self._counts.get(channel_id, 0) + n // 2
        self._chunk_indexes.append(_record(_CHUNK_INDEX, struct.pack("<QQQQI", start, end, chunk_start, chunk_length,
                                                                     len(offsets)) + offsets
                                           + struct.pack("<Q", self._offset - index_start)
                                           + _string(self._compression)
                                           + struct.pack("<QQ", len(records), len(data))))
