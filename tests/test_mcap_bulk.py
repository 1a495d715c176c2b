"""rail_adhesion.io.mcap_writer: the column-wise MCAP writer, read back by the mcap library (CRCs
validated, every record walked) and by rosbags, and against BagWriter's streaming path."""

from __future__ import annotations

import io
import time
import zlib

import numpy as np
import pytest
import zstandard
from mcap.reader import make_reader
from mcap.records import Chunk, MessageIndex
from mcap.stream_reader import StreamReader

from rail_adhesion.io.mcap_writer import McapBulkWriter, RecordRows


def _write(stream, messages, chunk_size, compression="zstd"):
    w = McapBulkWriter(stream, chunk_size=chunk_size, compression=compression)
    w.start(profile="ros2", library="test")
    s = w.register_schema("pkg/msg/A", "ros2msg", b"float64 x")
    ids = [w.register_channel(f"/t{i}", "cdr", s, {"k": str(i)}) for i in range(3)]
    half = len(messages) // 2
    for part in (messages[:half], messages[half:]):  # two calls: chunks span a call boundary
        w.add_messages([ids[c] for c, _, _ in part], [t for _, t, _ in part],
                       [d for _, _, d in part], range(len(part)))
    w.add_metadata("meta", {"a": "b"})
    w.add_message(ids[0], 10**9, b"last", 10**9, 7)
    w.finish()
    return ids


@pytest.mark.parametrize("compression", ["zstd", ""])
def test_bulk_file_reads_back_with_valid_crcs_and_indexes(compression):
    rng = np.random.default_rng(1)
    messages = [(int(rng.integers(0, 3)), int(t), rng.bytes(int(rng.integers(0, 300))))
                for t in np.sort(rng.integers(0, 10**8, 3000))]
    buf = io.BytesIO()
    ids = _write(buf, messages, chunk_size=20_000, compression=compression)
    expected = [(f"/t{c}", t, d) for c, t, d in messages] + [("/t0", 10**9, b"last")]

    reader = make_reader(io.BytesIO(buf.getvalue()), validate_crcs=True)
    summary = reader.get_summary()
    got = [(ch.topic, m.log_time, bytes(m.data)) for _, ch, m in reader.iter_messages(
        log_time_order=False)]
    assert got == expected
    stats = summary.statistics
    assert stats.message_count == len(expected) and stats.chunk_count == len(
        summary.chunk_indexes) > 5
    assert stats.channel_message_counts == {
        i: sum(1 for c, _, _ in expected if c == f"/t{i - 1}") for i in ids}
    assert stats.message_start_time == min(t for _, t, _ in expected)
    assert stats.message_end_time == 10**9 and stats.metadata_count == 1
    assert [s.name for s in summary.schemas.values()] == ["pkg/msg/A"]
    assert {c.topic: c.metadata for c in summary.channels.values()} == {
        f"/t{i}": {"k": str(i)} for i in range(3)}
    assert [m.metadata for m in reader.iter_metadata()] == [{"a": "b"}]

    # walk every record: each message index entry points at its message in the chunk
    records = list(StreamReader(io.BytesIO(buf.getvalue()), skip_magic=False,
                                emit_chunks=True).records)
    checked = 0
    for i, rec in enumerate(records):
        if not isinstance(rec, Chunk):
            continue
        raw = zstandard.decompress(rec.data) if rec.compression == "zstd" else rec.data
        assert len(raw) == rec.uncompressed_size and zlib.crc32(raw) == rec.uncompressed_crc
        j = i + 1
        while j < len(records) and isinstance(records[j], MessageIndex):
            for log_time, offset in records[j].records:
                assert raw[offset] == 0x05  # a message record starts there
                channel = int.from_bytes(raw[offset + 9:offset + 11], "little")
                stamp = int.from_bytes(raw[offset + 15:offset + 23], "little")
                assert (channel, stamp) == (records[j].channel_id, log_time)
                checked += 1
            j += 1
    assert checked == len(expected)


def test_bulk_writer_refuses_bad_input():
    w = McapBulkWriter(io.BytesIO())
    w.start()
    with pytest.raises(ValueError, match="unregistered channel"):
        w.add_messages([4], [0], [b""], [0])
    with pytest.raises(ValueError, match="one length"):
        w.add_messages([1, 1], [0], [b""], [0])
    with pytest.raises(ValueError, match="compression"):
        McapBulkWriter(io.BytesIO(), compression="lz4")


def test_offline_bag_bulk_equals_streaming(tmp_path):
    """The offline engine's bag written in bulk holds what BagWriter's per-message path
    writes: the same topics, counts, metadata.yaml, sequence numbers and stamps, the same
    bytes for the batch-encoded topics and the same decoded adhesion states and events
    (rclpy leaves CDR padding bytes of those unset, so their bytes may differ run to run)."""
    from rosbags.highlevel import AnyReader

    from rail_adhesion.io.bag import BagReader, BagWriter
    from rail_adhesion.pipeline import recording
    from rail_adhesion.pipeline.engine import run_offline
    from rail_adhesion.scenario.loader import scenario_from_dict

    sc = scenario_from_dict({
        "name": "bulk", "seed": 4, "speed_mps": 25.0,
        "track": {"sections": [{"kind": "straight", "length_m": 150},
                               {"kind": "transition", "length_m": 40},
                               {"kind": "curve", "length_m": 120, "radius_m": 800,
                                "cant_mm": 100, "direction": "right"}]},
        "adhesion": {"default": "dry", "patches": [{"start_m": 200, "end_m": 260,
                                                    "condition": "low"}]},
        "sensors": {"rate_hz": 200, "noise_scale": 1.0}}, ".")
    result = run_offline(sc)
    bags = {}
    for name, bulk in (("bulk", True), ("stream", False)):
        with BagWriter(tmp_path / name / "bag", bulk=bulk) as bag:
            recording.write_run_info(bag, sc)
            recording.write_simulation(bag, result.simulation)
            recording.write_detections(bag, result.estimates, result.detections)
        bags[name] = tmp_path / name / "bag"
    assert (bags["bulk"] / "metadata.yaml").read_text() == (
        bags["stream"] / "metadata.yaml").read_text()
    contents = {}
    for name, path in bags.items():
        with open(path / "bag_0.mcap", "rb") as f:
            reader = make_reader(f, validate_crcs=True)
            contents[name] = {(ch.topic, m.sequence): (m.log_time, bytes(m.data))
                              for _, ch, m in reader.iter_messages(log_time_order=False)}
    bulk, stream = contents["bulk"], contents["stream"]
    assert bulk.keys() == stream.keys() and len(bulk) > 1000
    rclpy_topics = {"/adhesion/state", "/adhesion/events"}
    for key, (t, data) in stream.items():
        assert bulk[key][0] == t
        if key[0] not in rclpy_topics:
            assert bulk[key][1] == data, key
    decoded = {name: [(topic, t, msg) for topic, t, msg in BagReader(p).messages(rclpy_topics)]
               for name, p in bags.items()}
    assert len(decoded["bulk"]) == len(decoded["stream"]) > 0
    for (ta, sa, ma), (tb, sb, mb) in zip(decoded["bulk"], decoded["stream"], strict=True):
        assert (ta, sa) == (tb, sb)
        assert repr(ma) == repr(mb)  # every field, nested ones and arrays included (nan = nan)
    with AnyReader([bags["bulk"]]) as reader:  # the independent reader decodes every message
        n = sum(1 for c, _, raw in reader.messages() if reader.deserialize(raw, c.msgtype))
    assert n == len(bulk)


def test_rows_write_the_same_file_as_messages():
    """add_rows (fixed-size messages, a sample per row) and add_record_rows (the same rows laid
    out as records, filled in place) write byte for byte what add_messages followed by flush
    writes for the same messages in the same order — and so does each with the chunks
    compressed and written by the worker thread (background)."""
    rng = np.random.default_rng(2)
    n = 1500
    payloads = [rng.integers(0, 256, (n, w), dtype=np.uint8) for w in (40, 97, 300)]
    t = np.sort(rng.integers(0, 10**9, n))
    files = []
    for mode in ("rows", "messages", "records"):
        for background in (False, True):
            buf = io.BytesIO()
            w = McapBulkWriter(buf, chunk_size=30_000, background=background)
            w.start(profile="ros2", library="test")
            s = w.register_schema("pkg/msg/A", "ros2msg", b"")
            ids = [w.register_channel(f"/t{i}", "cdr", s, {}) for i in range(3)]
            if mode == "rows":
                w.add_rows(ids, t, payloads, first_sequence=5)
            elif mode == "records":
                layout = RecordRows(ids, [(np.dtype([("data", "u1", (p.shape[1],))]),
                                           bytes(p.shape[1])) for p in payloads])
                rows = layout.rows(n)
                for j, p in enumerate(payloads):
                    rows[f"{j}:data"] = p
                w.add_record_rows(layout, rows, t, first_sequence=5)
            else:
                w.add_messages([ids[j] for _ in range(n) for j in range(3)], np.repeat(t, 3),
                               [payloads[j][k].tobytes() for k in range(n) for j in range(3)],
                               range(5, 5 + 3 * n))
                w.flush()
            w.finish()
            files.append(buf.getvalue())
    assert all(f == files[0] for f in files)
    reader = make_reader(io.BytesIO(files[0]), validate_crcs=True)
    assert reader.get_summary().statistics.message_count == 3 * n
    first = next(iter(reader.iter_messages(log_time_order=False)))
    assert first[2].sequence == 5 and bytes(first[2].data) == payloads[0][0].tobytes()


def test_record_rows_refuse_a_template_of_another_size():
    with pytest.raises(ValueError, match="template"):
        RecordRows([1], [(np.dtype([("x", "<f8")]), bytes(4))])


def test_bulk_bag_written_message_by_message_with_flushes(tmp_path):
    """The recorder node's path: one message at a time with a flush period, bulk. The bag
    holds what the streaming writer's holds (same metadata.yaml, sequences, stamps, bytes), and
    a copy taken right after a flush — a recorder killed there — recovers every message
    written before it."""
    from rail_adhesion.io import topics
    from rail_adhesion.io.bag import BagReader, BagWriter, recover_bag
    from rail_adhesion.io.mcap_writer import SINGLES_BATCH as BULK_BATCH

    rng = np.random.default_rng(2)
    names = [topics.WHEELSET_IMU.name, topics.POSITION.name, topics.CREEP_FORCES.name]
    n = 3 * BULK_BATCH + 17  # batches, a partial batch, flushes in between
    messages = [(names[k % 3], 1_000_000 * k, rng.bytes(int(rng.integers(8, 200))))
                for k in range(n)]
    cut = 2 * BULK_BATCH + 5
    # bulk with the chunks compressed and written by a worker thread (the recorder node's
    # writer), bulk in the caller's thread, the mcap library's streaming writer
    for name, bulk, background in (("background", True, True), ("bulk", True, False),
                                   ("stream", False, False)):
        with BagWriter(tmp_path / name / "bag", bulk=bulk, flush_period_s=0.25,
                       chunk_size=4096, background=background) as bag:
            for k, (topic, t_ns, data) in enumerate(messages):
                bag.write(topic, t_ns, data)
                if bulk and k == cut - 1:
                    bag.flush()
                    snapshot = tmp_path / f"killed_{name}"
                    snapshot.mkdir()
                    (snapshot / "killed_0.mcap").write_bytes(bag.path.read_bytes())
    assert (tmp_path / "bulk/bag/metadata.yaml").read_text() == (
        tmp_path / "stream/bag/metadata.yaml").read_text()
    # the worker writes the very bytes the caller's thread writes
    assert (tmp_path / "background/bag/bag_0.mcap").read_bytes() == (
        tmp_path / "bulk/bag/bag_0.mcap").read_bytes()
    contents = {}
    for name in ("bulk", "stream"):
        with open(tmp_path / name / "bag" / "bag_0.mcap", "rb") as f:
            contents[name] = [(ch.topic, m.sequence, m.log_time, bytes(m.data)) for _, ch, m
                              in make_reader(f, validate_crcs=True).iter_messages(
                                  log_time_order=False)]
    assert contents["bulk"] == contents["stream"] and len(contents["bulk"]) == n
    for name in ("background", "bulk"):
        recovered = tmp_path / f"recovered_{name}"
        recover_bag(tmp_path / f"killed_{name}" / "killed_0.mcap", recovered)
        got = sorted((t, bytes(d)) for _, t, d in BagReader(recovered).raw(names))
        assert got == sorted((t, d) for _, t, d in messages[:cut]), name


def test_background_chunk_errors_reach_the_caller():
    """A chunk the worker thread fails to write (disk full) raises in the caller at the next
    flush, not lost in the thread."""

    class Full(io.BytesIO):
        def write(self, data):
            if self.tell() > 20_000:
                raise OSError(28, "No space left on device")
            return super().write(data)

    rng = np.random.default_rng(5)
    w = McapBulkWriter(Full(), chunk_size=4096, background=True)
    w.start(profile="ros2", library="test")
    s = w.register_schema("pkg/msg/A", "ros2msg", b"")
    c = w.register_channel("/t", "cdr", s, {})
    with pytest.raises(OSError, match="No space"):
        for k in range(20_000):
            w.add_message(c, k, rng.bytes(50), k)
        w.flush()


def test_background_queue_is_bounded_in_bytes(monkeypatch):
    """With a slow disk the worker falls behind; the caller goes on until
    MAX_IN_FLIGHT_BYTES of records are queued, never beyond, and the file is byte for byte
    the one written without the worker."""
    from rail_adhesion.io import mcap_writer

    limit = 100_000
    monkeypatch.setattr(mcap_writer, "MAX_IN_FLIGHT_BYTES", limit)
    rng = np.random.default_rng(8)
    n = 3000
    payloads = [rng.integers(0, 256, (n, w), dtype=np.uint8) for w in (40, 97)]
    t = np.arange(n, dtype=np.int64) * 1000

    class Slow(io.BytesIO):
        def write(self, data):
            time.sleep(0.002)
            return super().write(data)

    files, peaks = [], []
    for background in (False, True):
        buf = Slow()
        w = McapBulkWriter(buf, chunk_size=30_000, background=background)
        w.start(profile="ros2", library="test")
        s = w.register_schema("pkg/msg/A", "ros2msg", b"")
        ids = [w.register_channel(f"/t{i}", "cdr", s, {}) for i in range(2)]
        peak, queued = [0], []
        if background:  # the records' bytes of the chunks handed over and not yet written
            submit = w._worker.submit

            def counted(fn, ch, t, records, *rest, _submit=submit, _queued=queued, _peak=peak):
                future = _submit(fn, ch, t, records, *rest)
                _queued.append((future, len(records)))
                _peak[0] = max(_peak[0], sum(n for f, n in _queued if not f.done()))
                return future
            monkeypatch.setattr(w._worker, "submit", counted)
        w.add_rows(ids, t, payloads, first_sequence=0)
        w.finish()
        files.append(buf.getvalue())
        peaks.append(peak[0])
    assert files[0] == files[1]
    assert 2 * 30_000 < peaks[1] <= limit  # several chunks queued, never more than the bound


def test_adhesion_outputs_encoded_in_batch_decode_to_their_values():
    """States and events of several frame ids, encoded a batch per type and frame: each
    message decodes (rclpy) to the values it was built from, in the given order."""
    from rail_adhesion_msgs.msg import AdhesionEvent as EventMsg
    from rail_adhesion_msgs.msg import AdhesionState as StateMsg
    from rclpy.serialization import deserialize_message

    from rail_adhesion.detection.outputs import AdhesionEvent, AdhesionState
    from rail_adhesion.pipeline.recording import output_blobs

    outputs = [
        AdhesionState(1.5, "track", 10.0, 5.0, 2, (0.125, 0.25, 0.5, 0.125), True, 1e-6,
                      0.3, float("nan"), 0.5, False),
        AdhesionEvent(1.5, "map", 7, 0, 3, 2.5, 10.0, 51.5, -0.1, 51.6, -0.2, 0.75,
                      float("nan")),
        AdhesionState(2.0, "other_frame", 15.0, 10.0, 255, (0.0, 0.0, 0.0, 0.0), False, 0.0,
                      float("nan"), 0.7, 0.0, True),
        AdhesionState(3.25, "track", 20.0, 15.0, 4, (0.5, 0.25, 0.125, 0.125), True, 2e-6,
                      1.0, 0.9, 0.75, True),
    ]
    blobs = output_blobs(outputs)
    assert len(blobs) == len(outputs)
    for d, blob in zip(outputs, blobs, strict=True):
        msg = deserialize_message(blob, EventMsg if isinstance(d, AdhesionEvent) else StateMsg)
        assert msg.header.frame_id == d.frame_id
        assert msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec == d.stamp_s
        for name, value in vars(d).items():
            if name in ("stamp_s", "frame_id"):
                continue
            got = getattr(msg, name)
            np.testing.assert_array_equal(np.asarray(got, float), np.asarray(value, float))


@pytest.mark.parametrize("compression", ["zstd", ""])
def test_chunk_record_is_the_mcap_librarys(compression):
    """The writer's chunk record (written without the library's buffer) holds the bytes of
    the mcap library's own Chunk record for the same fields, and says its length."""
    from mcap.data_stream import RecordBuilder

    data = bytes(range(256)) * 7 + b"tail"
    fields = dict(message_start_time=1_000_000_007, message_end_time=2**40 + 3,
                  uncompressed_size=123_456, uncompressed_crc=zlib.crc32(data))
    builder = RecordBuilder()
    Chunk(compression=compression, data=data, **fields).write(builder)
    expected = builder.end()
    out = io.BytesIO()
    writer = McapBulkWriter(out, compression=compression)
    length = writer._write_chunk_record(fields["message_start_time"],
                                        fields["message_end_time"],
                                        fields["uncompressed_size"],
                                        fields["uncompressed_crc"], data)
    assert out.getvalue() == expected
    assert length == len(expected)
