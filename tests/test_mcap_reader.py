"""rail_adhesion.io.mcap_reader: the chunk reader gives the mcap library's messages in the
library's log-time order (overlapping chunks, records between indexed messages, chunks without
message indexes), and records copied with McapBulkWriter.add_records make the file that
writing the same messages does."""

from __future__ import annotations

import io
import itertools

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap.writer import CompressionType, IndexType, Writer

from rail_adhesion.io.mcap_reader import HEADER_SIZE, ordered_batches, ordered_messages
from rail_adhesion.io.mcap_writer import McapBulkWriter


def _messages(seed: int, n: int = 4000):
    """(channel index, log time, data): log times shared between channels, distinct within
    one; data sizes from 0 to 200."""
    rng = np.random.default_rng(seed)
    t = np.sort(rng.choice(10**6, n, replace=False)) // 3 * 1000
    return [(k % 3, int(t[k]), rng.bytes(int(rng.integers(0, 200)))) for k in range(n)]


def _library_file(path, messages, index: bool = True) -> None:
    """A file of the mcap library's own Writer: schemas and channels inside its chunks;
    messages in two interleaved passes, so that chunks overlap in time."""
    with open(path, "wb") as f:
        w = Writer(f, chunk_size=8000, compression=CompressionType.ZSTD,
                   index_types=IndexType.ALL if index else IndexType.CHUNK)
        w.start("ros2", "test")
        s = w.register_schema("pkg/msg/A", "ros2msg", b"float64 x")
        ids = [w.register_channel(f"/t{i}", "cdr", s) for i in range(3)]
        for part in (messages[::2], messages[1::2]):
            for seq, (c, t, d) in enumerate(part):
                w.add_message(ids[c], t, d, t, seq)
        w.finish()


@pytest.mark.parametrize("index", [True, False])
def test_chunks_read_whole_give_the_librarys_messages_in_log_time_order(tmp_path, index):
    """Every message once; log times never go back; each topic's messages in the library's
    order; equal log times of a chunk in file order (``index`` False: chunks without message
    indexes, their records walked)."""
    messages = _messages(1)
    path = tmp_path / "a.mcap"
    _library_file(path, messages, index)
    with open(path, "rb") as f:
        reader = make_reader(f)
        assert len(reader.get_summary().chunk_indexes) > 10
        expected = [(ch.topic, m.log_time, bytes(m.data))
                    for _, ch, m in reader.iter_messages(log_time_order=True)]
    got = list(ordered_messages(path))
    assert sorted(got) == sorted(expected) and len(got) == len(messages)
    assert all(a[1] <= b[1] for a, b in itertools.pairwise(got))
    for topic in ("/t0", "/t1", "/t2"):
        assert [x for x in got if x[0] == topic] == [x for x in expected if x[0] == topic]
    some = [x for x in got if x[0] in ("/t0", "/t2")]
    assert list(ordered_messages(path, ["/t0", "/t2"])) == some
    # sizes and log times as arrays, every record framed by its 31-byte header
    names, batches, chunks = ordered_batches(path, ["/t1"])
    rows = [(names[int(c)], int(t), b.data(k), int(s))
            for b in batches for k, (c, t, s) in enumerate(zip(b.channel, b.log_ns, b.size,
                                                                strict=True))]
    assert [r[:3] for r in rows] == [x for x in expected if x[0] == "/t1"]
    assert all(size == len(data) for _, _, data, size in rows)
    # the library's first chunk holds the schema and the channels too; without message
    # indexes no chunk is known to hold only messages
    assert len(chunks) > 10 and not chunks[0].only_messages
    assert any(c.only_messages for c in chunks) == index


def _bulk_file(stream, messages, copy: bool) -> None:
    w = McapBulkWriter(stream, chunk_size=20_000)
    w.start(profile="ros2", library="test")
    s = w.register_schema("pkg/msg/A", "ros2msg", b"float64 x")
    ids = [w.register_channel(f"/t{i}", "cdr", s) for i in range(3)]
    ch = [ids[c] for c, _, _ in messages]
    t = [x[1] for x in messages]
    if copy:  # records as another file holds them: other channel ids, sequences, publish times
        head = np.zeros(len(messages), dtype=[("op", "u1"), ("length", "<u8"),
                                              ("channel", "<u2"), ("sequence", "<u4"),
                                              ("log", "<u8"), ("publish", "<u8")])
        head["op"], head["channel"], head["sequence"] = 5, 99, 12345
        head["publish"] = 7
        head["length"] = [len(d) + HEADER_SIZE - 9 for _, _, d in messages]
        records = b"".join(h.tobytes() + d for h, (_, _, d) in zip(head, messages, strict=True))
        w.add_records(np.array(ch), np.array(t), 3, np.frombuffer(records, np.uint8),
                      np.array([len(d) for _, _, d in messages]))
    else:
        w.add_messages(ch, t, [d for _, _, d in messages], range(3, 3 + len(messages)))
        w.flush()
    w.finish()


def test_copied_records_make_the_file_the_messages_make():
    messages = _messages(2, 3000)
    written, copied = io.BytesIO(), io.BytesIO()
    _bulk_file(written, messages, copy=False)
    _bulk_file(copied, messages, copy=True)
    assert copied.getvalue() == written.getvalue()
    reader = make_reader(io.BytesIO(copied.getvalue()), validate_crcs=True)
    got = [(ch.topic, m.log_time, m.publish_time, m.sequence, bytes(m.data))
           for _, ch, m in reader.iter_messages(log_time_order=False)]
    assert got == [(f"/t{c}", t, t, 3 + k, d) for k, (c, t, d) in enumerate(messages)]


def test_records_that_do_not_add_up_are_refused():
    w = McapBulkWriter(io.BytesIO())
    w.start()
    s = w.register_schema("pkg/msg/A", "ros2msg", b"")
    c = w.register_channel("/a", "cdr", s)
    with pytest.raises(ValueError, match="do not agree"):
        w.add_records(np.array([c]), np.array([1]), 0, np.zeros(HEADER_SIZE + 3, np.uint8),
                      np.array([4]))


def test_byte_rows_are_the_slices_of_the_buffer():
    from rail_adhesion.io.mcap_reader import byte_rows

    buffer = np.frombuffer(np.random.default_rng(4).bytes(5000), dtype=np.uint8)
    at = np.array([0, 17, 17, 4000, 4969], dtype=np.int64)
    rows = byte_rows(buffer, at, 31)
    assert rows.shape == (5, 31) and rows.flags.c_contiguous
    for k, a in enumerate(at.tolist()):
        assert rows[k].tobytes() == buffer.tobytes()[a:a + 31]
    assert byte_rows(buffer, at[:0], 31).shape == (0, 31)


def test_a_rewritten_file_has_its_new_summary_read(tmp_path):
    from rail_adhesion.io.mcap_reader import read_summary

    path = tmp_path / "a.mcap"
    _library_file(path, _messages(1, 300))
    first = read_summary(path)
    assert read_summary(path) is first  # read once per version of the file
    _library_file(path, _messages(2, 900))
    again = read_summary(path)
    counts = again.statistics.channel_message_counts
    assert again is not first and sum(counts.values()) == 900
