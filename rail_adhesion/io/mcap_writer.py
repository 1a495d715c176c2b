"""MCAP writer for many messages at once (the offline engine's recorder).

:class:`mcap.writer.Writer` spends ≈ 4 µs of Python per message (a record object, its field
packing, the message-index entry, the statistics). A whole simulated run is known in advance,
so this writer takes the messages as columns — channel ids, log times, CDR blobs — and lays out
each chunk's message records and message indexes with numpy (fixed 31-byte record headers,
then the data), leaving one join per chunk. Every other record (header, schemas, channels,
chunks, chunk indexes, metadata, statistics, summary offsets, footer) is written with the
mcap library's own record classes, in the layout its Writer produces: chunked, zstd, message
indexes, repeated schemas and channels in the summary, statistics, summary offsets, summary
CRC. Schemas and channels are written to the data section ahead of the chunks. Tests read
the result with the mcap library and with rosbags.

The interface is the part of :class:`mcap.writer.Writer` that :class:`rail_adhesion.io.bag.
BagWriter` uses, plus :meth:`McapBulkWriter.add_messages`.
"""

from __future__ import annotations

import struct
import zlib
from collections import defaultdict, deque
from collections.abc import Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from functools import partial
from itertools import chain
from typing import IO

import numpy as np
import zstandard
from mcap.data_stream import RecordBuilder
from mcap.opcode import Opcode
from mcap.records import (
    Channel,
    ChunkIndex,
    DataEnd,
    Footer,
    Header,
    Metadata,
    MetadataIndex,
    Schema,
    Statistics,
    SummaryOffset,
)

__all__ = ["McapBulkWriter", "RecordRows"]

MAGIC = b"\x89MCAP0\r\n"
#: Message record header: opcode, record length, channel id, sequence, log time, publish time.
_MESSAGE_HEADER = np.dtype([("op", "u1"), ("length", "<u8"), ("channel", "<u2"),
                            ("sequence", "<u4"), ("log", "<u8"), ("publish", "<u8")])
_HEADER_SIZE = _MESSAGE_HEADER.itemsize  # 31 (packed)
_COMPRESSIONS = ("zstd", "")


def _headers(ch, t, seq, sizes) -> np.ndarray:
    """Message record headers (opcode, length, channel, sequence, log = publish time)."""
    head = np.zeros(sizes.size, dtype=_MESSAGE_HEADER)
    head["op"] = int(Opcode.MESSAGE)
    head["length"] = sizes + (_HEADER_SIZE - 9)
    head["channel"] = ch
    head["sequence"] = seq
    head["log"] = t
    head["publish"] = t
    return head


def _message_indexes(ch: np.ndarray, t: np.ndarray, offsets: np.ndarray
                     ) -> tuple[bytes, dict[int, tuple[int, int]]]:
    """A chunk's message index records, one per channel in first-appearance order (as the
    library writes them), laid out in one buffer: their bytes and, per channel, (offset of
    its record in them, message count)."""
    ids, first, counts = np.unique(ch, return_index=True, return_counts=True)
    order = np.argsort(first, kind="stable")
    ids, counts = ids[order], counts[order]
    rank = np.empty(int(ids.max()) + 1, dtype=np.int64)
    rank[ids] = np.arange(ids.size)
    by_channel = np.argsort(rank[ch], kind="stable")  # each channel's rows, in order
    entries = np.empty((ch.size, 2), dtype="<u8")
    entries[:, 0] = t[by_channel]
    entries[:, 1] = offsets[by_channel]
    out = bytearray(15 * ids.size + 16 * ch.size)
    view = memoryview(out)
    where: dict[int, tuple[int, int]] = {}
    at, row = 0, 0
    flat = entries.view(np.uint8).reshape(-1)
    for channel, count in zip(ids.tolist(), counts.tolist(), strict=True):
        _INDEX_HEAD.pack_into(out, at, int(Opcode.MESSAGE_INDEX), 6 + 16 * count, channel,
                              16 * count)
        view[at + 15:at + 15 + 16 * count] = flat[16 * row:16 * (row + count)]
        where[channel] = (at, count)
        at += 15 + 16 * count
        row += count
    return bytes(out), where


def _grid_indexes(lo: int, hi: int, ids: tuple[int, ...], t: np.ndarray, starts: np.ndarray
                  ) -> tuple[bytes, dict[int, tuple[int, int]]]:
    """:func:`_message_indexes` of messages ``lo``..``hi``-1 of a grid of rows with one message
    per channel of ``ids`` (distinct) each, in that order: channel ``ids[k % c]`` for message
    k, whose log time is ``t[k]`` and record offset ``starts[k]``. Each channel's messages are
    every c-th, so its index entries are strided slices (no search)."""
    c = len(ids)
    pieces, where, at = [], {}, 0
    for k0 in range(lo, min(lo + c, hi)):  # first-appearance order: from message lo on
        entries = np.empty(((hi - k0 + c - 1) // c, 2), dtype="<u8")
        entries[:, 0] = t[k0:hi:c]
        entries[:, 1] = starts[k0:hi:c] - starts[lo]
        count = entries.shape[0]
        channel = ids[k0 % c]
        pieces.append(_INDEX_HEAD.pack(int(Opcode.MESSAGE_INDEX), 6 + 16 * count, channel,
                                       16 * count))
        pieces.append(entries.tobytes())
        where[channel] = (at, count)
        at += 15 + 16 * count
    return b"".join(pieces), where


#: a message index record's opcode, record length, channel id and entries' byte length
_INDEX_HEAD = struct.Struct("<BQHI")


class RecordRows:
    """Rows of message records for :meth:`McapBulkWriter.add_record_rows`: per row (a
    sample) one record per channel, in ``channel_ids`` order, each its 31-byte header then
    its payload. ``payloads[j]``: the CDR layout (a numpy structured dtype of fixed size,
    :class:`rail_adhesion.io.cdr.CdrLayout`) and the template bytes of channel j's message.
    Field ``"j:path"`` of a row is payload field ``path`` of channel j, so a caller encodes
    its columns straight into the chunk's bytes."""

    def __init__(self, channel_ids: Sequence[int],
                 payloads: Sequence[tuple[np.dtype, bytes]]) -> None:
        if len(channel_ids) != len(payloads):
            raise ValueError("one payload layout per channel")
        self.channel_ids = tuple(int(c) for c in channel_ids)
        self.payload_sizes = tuple(int(dt.itemsize) for dt, _ in payloads)
        names, formats, offsets, template, base = [], [], [], bytearray(), 0
        for j, (channel, (dt, data)) in enumerate(zip(self.channel_ids, payloads, strict=True)):
            if len(data) != dt.itemsize:
                raise ValueError(f"channel {channel}: template of {len(data)} bytes for a "
                                 f"layout of {dt.itemsize}")
            template += _headers(np.array([channel]), np.zeros(1, np.int64), np.zeros(1),
                                 np.array([dt.itemsize])).tobytes() + bytes(data)
            for name in ("sequence", "log", "publish"):
                f_dtype, f_offset = _MESSAGE_HEADER.fields[name][:2]
                names.append(f"{j}.{name}")
                formats.append(f_dtype)
                offsets.append(base + f_offset)
            for name in dt.names:
                f_dtype, f_offset = dt.fields[name][:2]
                names.append(f"{j}:{name}")
                formats.append(f_dtype)
                offsets.append(base + _HEADER_SIZE + f_offset)
            base += _HEADER_SIZE + dt.itemsize
        self.dtype = np.dtype({"names": names, "formats": formats, "offsets": offsets,
                               "itemsize": base})
        self._template = np.frombuffer(bytes(template), dtype=np.uint8)

    def rows(self, n: int) -> np.ndarray:
        """``n`` rows holding the templates (headers' sequence and times set by the writer)."""
        raw = np.empty((n, self._template.size), dtype=np.uint8)
        raw[:] = self._template
        return raw.view(self.dtype).reshape(n)


#: zstd level of the chunks: zstd's fast mode (-1), not the mcap library's 3. Measured on a
#: 10 km run's bag (sensor, position, ground-truth and estimate messages): 103.0 MB against
#: 101.6 MB (level 3) and 101.3 MB (level 1), for 1.6 µs of compression per sample against 2.6
#: (level 1) and 3.1 (level 3); uncompressed, the bag is 295 MB. Measured again on the chunks of
#: the 2 km benchmark route (61.0 MB of records, CPU time per sample): level −1 18.7 MB 3.3 µs,
#: −3 19.3 MB 2.7 µs, −7 23.3 MB 2.3 µs, 1 18.4 MB 4.5 µs, lz4 22.4 MB 2.1 µs, none 61.0 MB;
#: −1 kept: faster settings save ≤ 1.2 µs a sample (≈ 5 % of the engine) for bags 3–20 % larger
#: (docs/performance.md "Speed of the streamed engine").
ZSTD_LEVEL = -1


#: messages of single add_message calls taken into the pending columns at a time
SINGLES_BATCH = 1024
#: uncompressed chunk bytes the worker may hold queued before the caller waits for it (the
#: ``background`` writer). A part of the streamed engine at 500 Hz lays ≈ 7.5 MB of records out
#: at once; with room for a few parts the caller goes on to the next part while the worker
#: compresses this one's (with 4 chunks, ≈ 1 MB, it waited ≈ 0.8 s of a 12 km run's 3 s).
MAX_IN_FLIGHT_BYTES = 32 * 1024 * 1024


class McapBulkWriter:
    """Chunked MCAP written from message columns (module docstring)."""

    def __init__(self, stream: IO[bytes], chunk_size: int = 256 * 1024,
                 compression: str = "zstd", background: bool = False) -> None:
        """``background``: chunks that fill up while messages come in are compressed and
        written by one worker thread, in order (zstd and the file write release the GIL):
        a live recorder does not stall for them, and the caller waits only once
        :data:`MAX_IN_FLIGHT_BYTES` of records are queued; :meth:`flush`, :meth:`finish` and
        every other record wait for the chunks before them. The file's bytes are the same."""
        if compression not in _COMPRESSIONS:
            raise ValueError(f"compression must be one of {_COMPRESSIONS} (got {compression!r})")
        self._stream = stream
        self._chunk_size = int(chunk_size)
        self._compression = compression
        # one compressor for every chunk, at ZSTD_LEVEL
        self._zstd = zstandard.ZstdCompressor(level=ZSTD_LEVEL) if compression == "zstd" else None
        self._schemas: dict[int, Schema] = {}
        self._channels: dict[int, Channel] = {}
        self._chunk_indexes: list[ChunkIndex] = []
        self._metadata_indexes: list[MetadataIndex] = []
        self._counts: dict[int, int] = defaultdict(int)
        self._message_count = 0
        self._start: int | None = None
        self._end: int | None = None
        self._pending: list[tuple[np.ndarray, np.ndarray, np.ndarray, list[bytes]]] = []
        self._n_pending = 0
        self._singles: tuple[list, list, list, list] = ([], [], [], [])  # add_message's
        self._offset = 0
        # background: the worker owns the stream, the offset and the indexes while chunks are
        # in flight; the caller's thread touches them only after _drain()
        self._worker = (ThreadPoolExecutor(1, thread_name_prefix="mcap_chunks")
                        if background else None)
        self._in_flight: deque[tuple[Future, int]] = deque()  # with their records' bytes
        self._in_flight_bytes = 0

    # -- records written as they come -------------------------------------------------------
    def _write(self, data: bytes) -> None:
        self._stream.write(data)
        self._offset += len(data)

    def _write_record(self, record) -> int:
        builder = RecordBuilder()
        record.write(builder)
        data = builder.end()
        self._write(data)
        return len(data)

    def _write_chunk_record(self, t_lo: int, t_hi: int, uncompressed_size: int, crc: int,
                            data) -> int:
        """The bytes of :class:`mcap.records.Chunk`'s ``write`` (opcode, record length, start
        and end time, uncompressed size and CRC, compression name, data length, data), with
        the data written as it is instead of copied through a buffer twice; its length."""
        name = self._compression.encode()
        fields = struct.pack("<QQQI", t_lo, t_hi, uncompressed_size, crc)
        tail = struct.pack("<I", len(name)) + name + struct.pack("<Q", len(data))
        length = len(fields) + len(tail) + len(data)
        self._write(struct.pack("<BQ", Opcode.CHUNK, length) + fields + tail)
        self._write(data)
        return 9 + length

    def start(self, profile: str = "", library: str = "") -> None:
        self._write(MAGIC)
        self._write_record(Header(profile=profile, library=library))

    def register_schema(self, name: str, encoding: str, data: bytes) -> int:
        schema = Schema(id=len(self._schemas) + 1, name=name, encoding=encoding, data=data)
        self._schemas[schema.id] = schema
        self.flush()
        self._write_record(schema)
        return schema.id

    def register_channel(self, topic: str, message_encoding: str, schema_id: int,
                         metadata: dict[str, str] | None = None) -> int:
        channel = Channel(id=len(self._channels) + 1, topic=topic,
                          message_encoding=message_encoding, schema_id=schema_id,
                          metadata=dict(metadata or {}))
        self._channels[channel.id] = channel
        self.flush()
        self._write_record(channel)
        return channel.id

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        self.flush()
        offset = self._offset
        length = self._write_record(Metadata(name=name, metadata=dict(data)))
        self._metadata_indexes.append(MetadataIndex(offset=offset, length=length, name=name))

    # -- messages -----------------------------------------------------------------------------
    def add_message(self, channel_id: int, log_time: int, data: bytes, publish_time: int,
                    sequence: int = 0) -> None:
        """One message (the recorder node's case): collected in lists, taken into the pending
        columns :data:`SINGLES_BATCH` at a time and whenever anything else is written, so a
        message costs a few list appends."""
        if publish_time != log_time:
            raise ValueError("McapBulkWriter writes publish_time = log_time")
        if channel_id not in self._channels:
            raise ValueError(f"unregistered channel id(s) [{channel_id}]")
        if log_time < 0:
            raise ValueError("log times must be >= 0")
        ch, t, seq, blobs = self._singles
        ch.append(channel_id)
        t.append(log_time)
        seq.append(sequence)
        blobs.append(data)
        if len(blobs) >= SINGLES_BATCH:
            self._take_singles()
            if self._n_pending >= 4096:
                self._write_chunks(final=False)

    def _take_singles(self) -> None:
        """The messages of :meth:`add_message` so far, into the pending columns, in order."""
        ch, t, seq, blobs = self._singles
        if blobs:
            self._singles = ([], [], [], [])
            self._pending.append((np.asarray(ch, dtype=np.uint16), np.asarray(t, dtype=np.int64),
                                  np.asarray(seq, dtype=np.uint32), blobs))
            self._n_pending += len(blobs)

    def add_messages(self, channel_ids: Sequence[int], log_times: Sequence[int],
                     blobs: Sequence[bytes], sequences: Sequence[int]) -> None:
        """Append messages (publish time = log time), in this order, to the data section."""
        self._take_singles()
        ch = np.asarray(channel_ids, dtype=np.uint16)
        t = np.asarray(log_times, dtype=np.int64)
        seq = np.asarray(sequences, dtype=np.uint32)
        blobs = list(blobs)
        if not ch.shape == t.shape == seq.shape == (len(blobs),):
            raise ValueError("channel_ids, log_times, blobs and sequences need one length")
        if len(blobs) == 0:
            return
        unknown = set(np.unique(ch).tolist()) - set(self._channels)
        if unknown:
            raise ValueError(f"unregistered channel id(s) {sorted(unknown)}")
        if (t < 0).any():
            raise ValueError("log times must be >= 0")
        self._pending.append((ch, t, seq, blobs))
        self._n_pending += len(blobs)
        if self._n_pending >= 4096:
            self._write_chunks(final=False)

    def flush(self) -> None:
        """Write every pending message (as whole chunks) and flush the stream."""
        self._write_chunks(final=True)
        self._drain()
        self._stream.flush()

    def _chunk(self, ch, t, records, sizes, index=None) -> None:
        """:meth:`_write_chunk` now, or queued for the worker (at most a few in flight)."""
        if self._worker is None:
            self._write_chunk(ch, t, records, sizes, index)
            return
        while self._in_flight and (self._in_flight[0][0].done() or self._in_flight_bytes
                                   + len(records) > MAX_IN_FLIGHT_BYTES):
            self._settle()
        self._in_flight.append((self._worker.submit(self._write_chunk, ch, t, records, sizes,
                                                    index), len(records)))
        self._in_flight_bytes += len(records)

    def _settle(self) -> None:
        """Wait for the oldest chunk in flight (the worker's error is raised here)."""
        future, size = self._in_flight.popleft()
        self._in_flight_bytes -= size
        future.result()

    def _drain(self) -> None:
        """Wait for the chunks in flight (their errors are raised here)."""
        while self._in_flight:
            self._settle()

    def _write_chunks(self, final: bool) -> None:
        self._take_singles()
        if not self._pending:
            return
        ch = np.concatenate([p[0] for p in self._pending])
        t = np.concatenate([p[1] for p in self._pending])
        seq = np.concatenate([p[2] for p in self._pending])
        blobs = list(chain.from_iterable(p[3] for p in self._pending))
        self._pending = []
        self._n_pending = 0
        sizes = np.fromiter((len(b) for b in blobs), dtype=np.int64, count=len(blobs))
        n = len(blobs)
        for lo, hi in self._chunk_bounds(sizes):
            if hi == n and not final and int(np.sum(sizes[lo:] + _HEADER_SIZE)) <= (
                    self._chunk_size):
                self._pending = [(ch[lo:], t[lo:], seq[lo:], blobs[lo:])]   # keep filling
                self._n_pending = n - lo
                return
            head = _headers(ch[lo:hi], t[lo:hi], seq[lo:hi], sizes[lo:hi]).tobytes()
            parts = [head[i * _HEADER_SIZE:(i + 1) * _HEADER_SIZE] for i in range(hi - lo)]
            records = b"".join(chain.from_iterable(zip(parts, blobs[lo:hi], strict=True)))
            self._chunk(ch[lo:hi], t[lo:hi], records, sizes[lo:hi])

    def _chunk_bounds(self, sizes: np.ndarray) -> list[tuple[int, int]]:
        """[lo, hi) of each chunk: as mcap.writer.Writer, a chunk closes after the message that
        takes it past chunk_size."""
        total = np.cumsum(sizes + _HEADER_SIZE)
        bounds, lo, n = [], 0, sizes.size
        while lo < n:
            base = total[lo - 1] if lo else 0
            hi = min(int(np.searchsorted(total, base + self._chunk_size, side="right")) + 1, n)
            bounds.append((lo, hi))
            lo = hi
        return bounds

    def add_rows(self, channel_ids: Sequence[int], log_times: Sequence[int],
                 payloads: Sequence[np.ndarray], first_sequence: int) -> None:
        """Fixed-size messages in rows: for sample k and channel j (in ``channel_ids`` order)
        the message (channel_ids[j], log_times[k], payloads[j][k]) with sequence
        first_sequence + k·len(channel_ids) + j; ``payloads[j]`` is an (n, size_j) uint8
        array. Writes the same records, in the same order, as :meth:`add_messages` with those
        messages followed by :meth:`flush`, without a bytes object per message."""
        self._write_chunks(final=True)
        t = np.asarray(log_times, dtype=np.int64)
        n, c = t.size, len(channel_ids)
        payloads = [np.ascontiguousarray(p, dtype=np.uint8) for p in payloads]
        if len(payloads) != c or any(p.ndim != 2 or p.shape[0] != n for p in payloads):
            raise ValueError("payloads need one (n, size) uint8 array per channel")
        unknown = set(int(i) for i in channel_ids) - set(self._channels)
        if unknown:
            raise ValueError(f"unregistered channel id(s) {sorted(unknown)}")
        if n == 0:
            return
        widths = [_HEADER_SIZE + p.shape[1] for p in payloads]
        rows = np.zeros((n, sum(widths)), dtype=np.uint8)  # one sample's records per row
        ch = np.tile(np.asarray(channel_ids, dtype=np.uint16), n)
        tt = np.repeat(t, c)
        seq = (first_sequence + np.arange(n * c)).astype(np.uint32)
        sizes = np.tile([p.shape[1] for p in payloads], n).astype(np.int64)
        head = _headers(ch, tt, seq, sizes).view(np.uint8).reshape(n, c, _HEADER_SIZE)
        at = 0
        for j, p in enumerate(payloads):
            rows[:, at:at + _HEADER_SIZE] = head[:, j]
            rows[:, at + _HEADER_SIZE:at + widths[j]] = p
            at += widths[j]
        flat = rows.reshape(-1)
        starts = np.concatenate([[0], np.cumsum(sizes + _HEADER_SIZE)])
        for lo, hi in self._chunk_bounds(sizes):
            self._chunk(ch[lo:hi], tt[lo:hi], flat[starts[lo]:starts[hi]].tobytes(),
                        sizes[lo:hi])

    def _check_batch(self, channel_ids, log_times: np.ndarray) -> bool:
        """Whether a batch of messages on ``channel_ids`` at ``log_times`` has any; raises
        for an unregistered channel or a negative time."""
        unknown = set(channel_ids) - set(self._channels)
        if unknown:
            raise ValueError(f"unregistered channel id(s) {sorted(unknown)}")
        if log_times.size == 0:
            return False
        if (log_times < 0).any():
            raise ValueError("log times must be >= 0")
        return True

    def add_records(self, channel_ids: np.ndarray, log_times: np.ndarray,
                    first_sequence: int, records: np.ndarray, sizes: np.ndarray) -> None:
        """Message records copied from another file: ``records`` (uint8) holds them back to
        back, record k with ``sizes[k]`` bytes of data; their headers are rewritten (channel
        ``channel_ids[k]``, sequence first_sequence + k, log = publish time ``log_times[k]``),
        the data is not touched. Pending messages are written first; the records then fill
        chunks as :meth:`add_messages` followed by :meth:`flush` would."""
        self._write_chunks(final=True)
        ch = np.asarray(channel_ids, dtype=np.uint16)
        t = np.asarray(log_times, dtype=np.int64)
        sizes = np.asarray(sizes, dtype=np.int64)
        n = sizes.size
        starts = np.concatenate([[0], np.cumsum(sizes + _HEADER_SIZE)])
        if ch.shape != (n,) or t.shape != (n,) or records.shape != (int(starts[-1]),):
            raise ValueError("records, sizes, channel_ids and log_times do not agree")
        if not self._check_batch(np.unique(ch).tolist(), t):
            return
        buf = np.array(records, dtype=np.uint8)  # a copy: the caller's bytes stay as they were
        seq = (first_sequence + np.arange(n)).astype(np.uint32)
        head = _headers(ch, t, seq, sizes).view(np.uint8).reshape(n, _HEADER_SIZE)
        buf[starts[:-1, None] + np.arange(_HEADER_SIZE)] = head
        for lo, hi in self._chunk_bounds(sizes):
            self._chunk(ch[lo:hi], t[lo:hi], buf[starts[lo]:starts[hi]].tobytes(), sizes[lo:hi])

    def add_chunk(self, chunk: bytes, message_indexes: bytes, index: ChunkIndex,
                  counts: dict[int, int]) -> None:
        """A chunk record and its message index records copied from another file as they
        are (compressed data untouched): ``index`` its chunk index there, ``counts`` its
        messages per channel. Its channel ids must be this file's for the same topics (the
        caller's check); pending messages are written first."""
        unknown = set(counts) - set(self._channels)
        if unknown:
            raise ValueError(f"unregistered channel id(s) {sorted(unknown)}")
        if len(chunk) != index.chunk_length or len(message_indexes) != (
                index.message_index_length):
            raise ValueError("chunk bytes do not match their index")
        self.flush()
        chunk_start = self._offset
        self._write(chunk)
        self._write(message_indexes)
        shift = chunk_start - index.chunk_start_offset
        self._chunk_indexes.append(ChunkIndex(
            message_start_time=index.message_start_time,
            message_end_time=index.message_end_time, chunk_start_offset=chunk_start,
            chunk_length=index.chunk_length,
            message_index_offsets={c: o + shift for c, o in index.message_index_offsets.items()},
            message_index_length=index.message_index_length, compression=index.compression,
            compressed_size=index.compressed_size, uncompressed_size=index.uncompressed_size))
        for channel, n in counts.items():
            self._counts[channel] += int(n)
            self._message_count += int(n)
        lo, hi = index.message_start_time, index.message_end_time
        self._start = lo if self._start is None else min(self._start, lo)
        self._end = hi if self._end is None else max(self._end, hi)

    def add_record_rows(self, layout: RecordRows, rows: np.ndarray, log_times: Sequence[int],
                        first_sequence: int) -> None:
        """The messages of :meth:`add_rows` from rows of ``layout`` whose payload fields the
        caller has filled (:meth:`RecordRows.rows`): the headers' sequence and times are set
        here and the rows' bytes go to the chunks as they are (no copy of the payloads)."""
        self._write_chunks(final=True)
        t = np.asarray(log_times, dtype=np.int64)
        n, c = t.size, len(layout.channel_ids)
        if rows.shape != (n,) or rows.dtype != layout.dtype:
            raise ValueError("rows need one record row of the layout per log time")
        if not self._check_batch(layout.channel_ids, t):
            return
        base = np.arange(n, dtype=np.int64) * c + first_sequence
        for j in range(c):
            rows[f"{j}.sequence"] = base + j
            rows[f"{j}.log"] = t
            rows[f"{j}.publish"] = t
        ch = np.tile(np.asarray(layout.channel_ids, dtype=np.uint16), n)
        tt = np.repeat(t, c)
        sizes = np.tile(np.asarray(layout.payload_sizes, dtype=np.int64), n)
        flat = rows.view(np.uint8).reshape(-1)
        starts = np.concatenate([[0], np.cumsum(sizes + _HEADER_SIZE)])
        grid = len(set(layout.channel_ids)) == c
        for lo, hi in self._chunk_bounds(sizes):
            # the index is laid out where the chunk is compressed (the worker, if any)
            index = (partial(_grid_indexes, lo, hi, layout.channel_ids, tt, starts) if grid
                     else None)
            self._chunk(ch[lo:hi], tt[lo:hi], memoryview(flat[starts[lo]:starts[hi]]),
                        sizes[lo:hi], index)

    def _write_chunk(self, ch, t, records, sizes, index=None) -> None:
        """One chunk of message records (bytes, or a memoryview of them; ``sizes``: their
        data lengths) and its message indexes (``index``: as :func:`_message_indexes` gives
        them, or a function giving them, else made here)."""
        n = sizes.size
        if callable(index):
            index = index()
        if self._zstd is not None:
            data = self._zstd.compress(records)
        else:
            data = bytes(records)
        t_lo, t_hi = int(t.min()), int(t.max())
        chunk_start = self._offset
        chunk_length = self._write_chunk_record(t_lo, t_hi, len(records), zlib.crc32(records),
                                                data)
        if index is None:
            offsets = np.concatenate([[0], np.cumsum(sizes + _HEADER_SIZE)[:-1]])
            index = _message_indexes(ch, t, offsets)
        index, index_offsets = index
        index_start = self._offset
        for channel, (_, count) in index_offsets.items():
            self._counts[channel] += count
        self._write(index)
        self._chunk_indexes.append(ChunkIndex(
            message_start_time=t_lo, message_end_time=t_hi, chunk_start_offset=chunk_start,
            chunk_length=chunk_length,
            message_index_offsets={ch_id: index_start + at
                                   for ch_id, (at, _) in index_offsets.items()},
            message_index_length=len(index), compression=self._compression,
            compressed_size=len(data), uncompressed_size=len(records)))
        self._message_count += n
        self._start = t_lo if self._start is None else min(self._start, t_lo)
        self._end = t_hi if self._end is None else max(self._end, t_hi)

    # -- summary ------------------------------------------------------------------------------
    def finish(self) -> None:
        """Pending chunks, the data end, the summary section and the footer."""
        self.flush()
        self._write_record(DataEnd(data_section_crc=0))
        summary_start = self._offset
        builder = RecordBuilder()
        offsets: list[SummaryOffset] = []

        def group(opcode, records) -> None:
            begin = builder.count
            for r in records:
                r.write(builder)
            offsets.append(SummaryOffset(group_opcode=opcode, group_start=summary_start + begin,
                                         group_length=builder.count - begin))

        group(Opcode.SCHEMA, self._schemas.values())
        group(Opcode.CHANNEL, self._channels.values())
        group(Opcode.STATISTICS, [Statistics(
            message_count=self._message_count, schema_count=len(self._schemas),
            channel_count=len(self._channels), attachment_count=0,
            metadata_count=len(self._metadata_indexes), chunk_count=len(self._chunk_indexes),
            message_start_time=self._start or 0, message_end_time=self._end or 0,
            channel_message_counts=dict(self._counts))])
        group(Opcode.CHUNK_INDEX, self._chunk_indexes)
        group(Opcode.ATTACHMENT_INDEX, [])
        group(Opcode.METADATA_INDEX, self._metadata_indexes)
        summary_offset_start = summary_start + builder.count
        for o in offsets:
            o.write(builder)
        summary = builder.end()
        crc = zlib.crc32(summary)
        crc = zlib.crc32(struct.pack("<BQQQ", int(Opcode.FOOTER), 8 + 8 + 4, summary_start,
                                     summary_offset_start), crc)
        self._write(summary)
        self._write_record(Footer(summary_start=summary_start,
                                  summary_offset_start=summary_offset_start, summary_crc=crc))
        self._write(MAGIC)
        self._stream.flush()
        if self._worker is not None:
            self._worker.shutdown()
