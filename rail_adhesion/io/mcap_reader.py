"""Raw messages of an MCAP file in log-time order, a whole chunk at a time.

The mcap library's ordered iteration keeps a heap of every message of the chunks that overlap
in time (≈ 20 µs a message in Python); the offline replay reads millions of messages. Here each
chunk the summary's chunk index lists is read and decompressed in one piece, its message
records split with one loop, and the messages released in log-time order once no chunk still
to come can start before them (chunks taken by start time, a stable sort among the released:
equal log times stay in file order, as the library's iteration keeps them). Needs a file with
a summary (:class:`rail_adhesion.io.bag.BagReader` has checked it); chunks in zstd or
uncompressed, the compressions the project's writers use.
"""

from __future__ import annotations

import struct
from collections.abc import Iterable, Iterator
from pathlib import Path

import numpy as np

__all__ = ["ordered_messages"]

_OP_CHUNK = 0x06
_OP_MESSAGE = 0x05
_RECORD = struct.Struct("<BQ")
_MESSAGE = struct.Struct("<HIQQ")
_CHUNK_HEAD = struct.Struct("<QQQII")  # start, end, uncompressed size, crc, compression length


def ordered_messages(path: str | Path, topics: Iterable[str] | None = None
                     ) -> Iterator[tuple[str, int, bytes]]:
    """(topic, log time [ns], CDR bytes) of the messages of ``topics`` (None: all), in
    log-time order (module docstring)."""
    import zstandard
    from mcap.reader import make_reader

    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
        names = {cid: ch.topic for cid, ch in summary.channels.items()}
        wanted = {cid for cid, name in names.items() if topics is None or name in set(topics)}
        chunks = sorted(summary.chunk_indexes,
                        key=lambda c: (c.message_start_time, c.chunk_start_offset))
        decompress = zstandard.ZstdDecompressor()
        pending: list[tuple[int, str, bytes]] = []
        for i, index in enumerate(chunks):
            pending += _chunk_messages(f, index, decompress, names, wanted)
            upto = chunks[i + 1].message_start_time if i + 1 < len(chunks) else None
            pending.sort(key=lambda m: m[0])  # stable: file order among equal log times
            if upto is None:
                cut = len(pending)
            else:
                times = np.fromiter((m[0] for m in pending), dtype=np.int64, count=len(pending))
                cut = int(np.searchsorted(times, upto, side="left"))
            for log_ns, topic, data in pending[:cut]:
                yield topic, log_ns, data
            pending = pending[cut:]


def _chunk_messages(f, index, decompress, names: dict, wanted: set
                    ) -> list[tuple[int, str, bytes]]:
    """The wanted message records of one chunk, in file order."""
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
    out = []
    at, end = 0, len(records)
    head, msg = _RECORD.size, _MESSAGE.size
    while at < end:
        opcode, length = _RECORD.unpack_from(records, at)
        if opcode == _OP_MESSAGE:
            channel, _seq, log_ns, _pub = _MESSAGE.unpack_from(records, at + head)
            if channel in wanted:
                out.append((log_ns, names[channel],
                            records[at + head + msg:at + head + length]))
        at += head + length
    return out
