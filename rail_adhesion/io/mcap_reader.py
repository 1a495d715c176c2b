"""Raw messages of an MCAP file in log-time order, a whole chunk at a time, as numpy columns.

The mcap library's ordered iteration keeps a heap of every message of the chunks that overlap
in time (≈ 20 µs a message in Python); the offline replay reads millions of messages. Here each
chunk the summary's chunk index lists is read and decompressed in one piece and its message
records are located from the chunk's message indexes (the records between indexed ones —
schemas, channels, unindexed messages — are walked one by one), so no Python runs per message:
a chunk becomes a :class:`RecordBatch`, its records' bytes and their offsets, data lengths, log
times and channels as arrays. Messages are released in log-time order once no chunk still to
come can start before them (chunks taken by start time, a stable sort among the released:
equal log times stay in file order, as the library's iteration keeps them). Needs a file with
a summary (:class:`rail_adhesion.io.bag.BagReader` has checked it); chunks in zstd or
uncompressed, the compressions the project's writers use.
"""

from __future__ import annotations

import struct
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import NamedTuple

import numpy as np

__all__ = ["HEADER_SIZE", "ChunkInfo", "ChunkLog", "RecordBatch", "chunk_bytes",
           "concat_batches", "ordered_batches", "ordered_messages", "read_summary"]

_OP_CHUNK = 0x06
_OP_MESSAGE = 0x05
_OP_MESSAGE_INDEX = 0x07
_RECORD = struct.Struct("<BQ")
_MESSAGE = struct.Struct("<HIQQ")
_CHUNK_HEAD = struct.Struct("<QQQII")  # start, end, uncompressed size, crc, compression length
#: a message record's header: opcode, length, channel, sequence, log time, publish time
HEADER_SIZE = _RECORD.size + _MESSAGE.size  # 31
_HEADER = np.dtype([("op", "u1"), ("length", "<u8"), ("channel", "<u2"), ("sequence", "<u4"),
                    ("log", "<u8"), ("publish", "<u8")])


class RecordBatch(NamedTuple):
    """Message records back to back in ``buffer`` (uint8): record k's header starts at
    ``offset[k]``, its data (``size[k]`` bytes) follows the 31-byte header; ``log_ns`` and
    ``channel`` (the file's channel ids) from the headers, ``chunk`` where it was read."""

    buffer: np.ndarray
    offset: np.ndarray
    size: np.ndarray
    log_ns: np.ndarray
    channel: np.ndarray
    chunk: np.ndarray  # the ordinal in :attr:`ChunkLog.chunks` of each record's chunk

    def __len__(self) -> int:
        return int(self.offset.size)

    def take(self, rows: np.ndarray) -> RecordBatch:
        """The records ``rows`` (indexes or a mask), in that order, packed into a new buffer."""
        offset, size = self.offset[rows], self.size[rows]
        lengths = size + HEADER_SIZE
        starts = np.zeros(offset.size, dtype=np.int64)
        np.cumsum(lengths[:-1], out=starts[1:])
        buffer = self.buffer[gather_index(offset, lengths, starts)]
        return RecordBatch(buffer, starts, size, self.log_ns[rows], self.channel[rows],
                           self.chunk[rows])

    def select(self, rows: np.ndarray) -> RecordBatch:
        """The records ``rows``, in that order, in the same buffer (no bytes copied)."""
        return RecordBatch(self.buffer, self.offset[rows], self.size[rows], self.log_ns[rows],
                           self.channel[rows], self.chunk[rows])

    @property
    def nbytes(self) -> int:
        """Bytes of the records (headers and data)."""
        return int(self.size.sum()) + HEADER_SIZE * len(self)

    def data(self, k: int) -> bytes:
        """Record k's message data."""
        at = int(self.offset[k]) + HEADER_SIZE
        return self.buffer[at:at + int(self.size[k])].tobytes()

    def prefix_rows(self, rows: np.ndarray, width: int, columns: np.ndarray | None = None
                    ) -> np.ndarray:
        """The first ``width`` data bytes of the records ``rows`` as an (n, width) uint8 array
        (every one of them holds at least ``width``: callers check ``size``); with
        ``columns`` (byte positions < width) only those are read, the others left 0."""
        # whole rows gathered, then the bytes outside ``columns`` zeroed: faster than
        # gathering the columns byte by byte
        out = byte_rows(self.buffer, self.offset[rows] + HEADER_SIZE, width)
        if columns is not None:
            keep = np.zeros(width, dtype=np.uint8)
            keep[columns] = 1
            out *= keep
        return out


def byte_rows(buffer: np.ndarray, at: np.ndarray, width: int) -> np.ndarray:
    """``buffer[at[k]:at[k] + width]`` for every k as a new (n, width) uint8 array, gathered
    a row at a time from a sliding-window view (≈ 8× faster than indexing byte by byte)."""
    if at.size == 0 or width == 0:
        return np.zeros((at.size, width), dtype=np.uint8)
    return np.lib.stride_tricks.sliding_window_view(buffer, width)[at]


def gather_index(offset: np.ndarray, lengths: np.ndarray, starts: np.ndarray) -> np.ndarray:
    """Indexes into a buffer that pick the runs [offset[k], offset[k] + lengths[k]) back to
    back (``starts``: where each run begins in the result, the cumulative lengths)."""
    total = int(starts[-1] + lengths[-1]) if lengths.size else 0
    return np.arange(total, dtype=np.int64) + np.repeat(offset - starts, lengths)


def concat_batches(batches: list[RecordBatch]) -> RecordBatch:
    """The records of ``batches`` one after the other, in one buffer."""
    batches = [b for b in batches if len(b)]
    if len(batches) == 1:
        return batches[0]
    if not batches:
        return _empty()
    buffers: dict[int, tuple[np.ndarray, int]] = {}  # each buffer once, by identity
    at = 0
    for b in batches:
        if id(b.buffer) not in buffers:
            buffers[id(b.buffer)] = (b.buffer, at)
            at += b.buffer.size
    buffer = (batches[0].buffer if len(buffers) == 1
              else np.concatenate([buf for buf, _ in buffers.values()]))
    return RecordBatch(buffer,
                       np.concatenate([b.offset + buffers[id(b.buffer)][1] for b in batches]),
                       *(np.concatenate([getattr(b, f) for b in batches])
                         for f in ("size", "log_ns", "channel", "chunk")))


def _empty() -> RecordBatch:
    z = np.zeros(0, dtype=np.int64)
    return RecordBatch(np.zeros(0, dtype=np.uint8), z, z, z, np.zeros(0, dtype=np.uint16), z)


class ChunkInfo(NamedTuple):
    """A chunk read: its index (the summary's ``ChunkIndex``), whether it holds message
    records only (every byte covered by its message indexes: it can be copied into another
    file as it is, given the same channel ids) and the channel ids it has messages on."""

    index: object
    only_messages: bool
    channels: frozenset


class ChunkLog(NamedTuple):
    """What :func:`ordered_batches` reads: channel id → topic, the batches, and the chunks
    read so far (filled as the batches are taken)."""

    names: dict[int, str]
    batches: Iterator[RecordBatch]
    chunks: list[ChunkInfo]


#: summaries read, by file (path, inode, size, modification time): the last few
_SUMMARIES: dict[tuple, object] = {}


def read_summary(path: str | Path, f=None):
    """The mcap library's summary of the file at ``path`` (None: it has none), read once per
    version of the file: a bag's reader, its replay's input and its first axle load each ask
    for it (≈ 1500 chunk indexes read in Python on a 12 km bag). Read from ``f`` if given
    (an open binary file of ``path``). Callers only read it."""
    from mcap.reader import make_reader

    st = Path(path).stat()
    key = (str(Path(path).resolve()), st.st_ino, st.st_size, st.st_mtime_ns)
    if key not in _SUMMARIES:
        if f is None:
            with open(path, "rb") as g:
                summary = make_reader(g).get_summary()
        else:
            summary = make_reader(f).get_summary()
        while len(_SUMMARIES) >= 8:
            _SUMMARIES.pop(next(iter(_SUMMARIES)))
        _SUMMARIES[key] = summary
    return _SUMMARIES[key]


def ordered_batches(path: str | Path, topics: Iterable[str] | None = None) -> ChunkLog:
    """The records of ``topics`` (None: all) in log-time order, one :class:`RecordBatch`
    per chunk read (module docstring)."""
    f = open(path, "rb")  # closed by the generator
    try:
        summary = read_summary(path, f)
    except BaseException:
        f.close()
        raise
    names = {cid: ch.topic for cid, ch in summary.channels.items()}
    chosen = None if topics is None else set(topics)
    wanted = np.array(sorted(cid for cid, name in names.items()
                             if chosen is None or name in chosen), dtype=np.int64)
    chunks = sorted((c for c in summary.chunk_indexes
                     if not c.message_index_offsets
                     or np.isin(list(c.message_index_offsets), wanted).any()),
                    key=lambda c: (c.message_start_time, c.chunk_start_offset))
    read: list[ChunkInfo] = []
    return ChunkLog(names, _released(f, chunks, wanted, read), read)


def _released(f, chunks: list, wanted: np.ndarray, read: list) -> Iterator[RecordBatch]:
    import zstandard

    decompress = zstandard.ZstdDecompressor()
    is_wanted = np.zeros(65536, dtype=bool)  # by channel id (u16)
    is_wanted[wanted] = True
    pending = _empty()
    with f:
        for i, index in enumerate(chunks):
            got, only_messages = _chunk_records(f, index, decompress, len(read))
            read.append(ChunkInfo(index, only_messages,
                                  frozenset(np.unique(got.channel).tolist())))
            got = got.select(np.flatnonzero(is_wanted[got.channel]))
            pending = concat_batches([pending, got])
            order = np.argsort(pending.log_ns, kind="stable")  # file order among equal times
            cut = order.size
            if i + 1 < len(chunks):
                cut = int(np.searchsorted(pending.log_ns[order], chunks[i + 1].message_start_time,
                                          side="left"))
            if cut:
                yield pending.select(order[:cut])
            pending = pending.select(order[cut:])
            if pending.nbytes * 4 < pending.buffer.size:  # few left: not the whole buffer kept
                pending = pending.take(np.arange(len(pending)))


def chunk_bytes(path: str | Path, index) -> tuple[bytes, bytes]:
    """The chunk record of ``index`` and its message index records, as the file holds them."""
    with open(path, "rb") as f:
        f.seek(index.chunk_start_offset)
        chunk = f.read(index.chunk_length)
        f.seek(index.chunk_start_offset + index.chunk_length)
        return chunk, f.read(index.message_index_length)


def _chunk_records(f, index, decompress, ordinal: int) -> tuple[RecordBatch, bool]:
    """Every message record of one chunk, in file order, and whether the chunk holds nothing
    else."""
    f.seek(index.chunk_start_offset)
    opcode, length = _RECORD.unpack(f.read(_RECORD.size))
    if opcode != _OP_CHUNK:
        raise ValueError(f"no chunk record at offset {index.chunk_start_offset}")
    body = f.read(length)
    _start, _end, size, _crc, n_comp = _CHUNK_HEAD.unpack_from(body, 0)
    pos = _CHUNK_HEAD.size
    compression = body[pos:pos + n_comp].decode()
    pos += n_comp
    (n_records,) = struct.unpack_from("<Q", body, pos)
    pos += 8
    data = body[pos:pos + n_records]
    if compression == "zstd":
        records = decompress.decompress(data, max_output_size=size)
    elif compression == "":
        records = data
    else:
        raise ValueError(f"chunk compression {compression!r} is not supported")
    buffer = np.frombuffer(records, dtype=np.uint8)
    offset, only_messages = _message_offsets(f, index, records, buffer)
    where = f"chunk at offset {index.chunk_start_offset}"
    if offset.size and (offset[-1] + HEADER_SIZE > buffer.size or offset[0] < 0):
        raise ValueError(f"{where}: its message index points past its records")
    head = byte_rows(buffer, offset, HEADER_SIZE).view(_HEADER).reshape(-1)
    size = head["length"].astype(np.int64) - (HEADER_SIZE - _RECORD.size)
    if (head["op"] != _OP_MESSAGE).any() or (size < 0).any() or (
            offset + HEADER_SIZE + size > buffer.size).any():
        raise ValueError(f"{where}: its message index points at a record that is not a "
                         "message")
    return RecordBatch(buffer, offset, size, head["log"].astype(np.int64),
                       head["channel"].astype(np.uint16),
                       np.full(offset.size, ordinal, dtype=np.int64)), only_messages


def _field(buffer: np.ndarray, at: np.ndarray, dtype: str) -> np.ndarray:
    """The little-endian integers of ``dtype`` at the byte positions ``at``, as int64."""
    width = np.dtype(dtype).itemsize
    return byte_rows(buffer, at, width).view(dtype).reshape(-1).astype(np.int64)


def _message_offsets(f, index, records: bytes, buffer: np.ndarray) -> tuple[np.ndarray, bool]:
    """Offsets in the chunk of its message records, in file order: those its message indexes
    list, and any found by walking the bytes the indexed records leave uncovered; and whether
    the indexed records cover the whole chunk."""
    indexed = _indexed_offsets(f, index)
    if indexed.size and (indexed[0] < 0 or indexed[-1] + HEADER_SIZE > len(records)):
        raise ValueError(f"chunk at offset {index.chunk_start_offset}: its message index "
                         "points past its records")
    if indexed.size:
        ends = indexed + _RECORD.size + _field(buffer, indexed + 1, "<u8")
        starts = np.concatenate([[0], ends])
        stops = np.concatenate([indexed, [len(records)]])
        gaps = np.flatnonzero(starts != stops)
    else:
        starts, stops, gaps = np.array([0]), np.array([len(records)]), np.array([0])
    found = [_walk(records, int(starts[g]), int(stops[g])) for g in gaps.tolist()]
    if not any(found):
        return indexed, not gaps.size
    return np.unique(np.concatenate([indexed, *(np.asarray(x, np.int64) for x in found)])), False


def _indexed_offsets(f, index) -> np.ndarray:
    """The record offsets the chunk's message index records list, sorted."""
    if not index.message_index_offsets:
        return np.zeros(0, dtype=np.int64)
    f.seek(index.chunk_start_offset + index.chunk_length)
    body = f.read(index.message_index_length)
    parts, at = [], 0
    while at + _RECORD.size <= len(body):
        opcode, length = _RECORD.unpack_from(body, at)
        at += _RECORD.size
        if opcode == _OP_MESSAGE_INDEX:
            (n_bytes,) = struct.unpack_from("<I", body, at + 2)
            entries = np.frombuffer(body, dtype="<u8", count=n_bytes // 8, offset=at + 6)
            parts.append(entries[1::2].astype(np.int64))
        at += length
    return np.sort(np.concatenate(parts)) if parts else np.zeros(0, dtype=np.int64)


def _walk(records: bytes, at: int, end: int) -> list[int]:
    """Offsets of the message records in ``records[at:end]``, read one by one."""
    out = []
    while at < end:
        opcode, length = _RECORD.unpack_from(records, at)
        if opcode == _OP_MESSAGE:
            out.append(at)
        at += _RECORD.size + length
    return out


def ordered_messages(path: str | Path, topics: Iterable[str] | None = None
                     ) -> Iterator[tuple[str, int, bytes]]:
    """(topic, log time [ns], CDR bytes) of the messages of ``topics`` (None: all), in
    log-time order (module docstring)."""
    names, batches, _ = ordered_batches(path, topics)
    for batch in batches:
        channel, log_ns = batch.channel.tolist(), batch.log_ns.tolist()
        for k in range(len(batch)):
            yield names[channel[k]], log_ns[k], batch.data(k)
