"""Offline replay: a recorded bag's sensor messages through the estimator and the detector in
one process, no DDS, in parts as the offline engine streams (:mod:`rail_adhesion.pipeline.
stream`).

The ROS replay (``ros/engine.py``) publishes the recorded topics; the estimator node puts each
stamp's messages in the pipeline's order (position, wheelset IMU, suspended-mass IMU,
deflection) and runs the stage on them; the detector node takes each estimate; the recorder
writes the replayed topics, the estimates, the states and the events. Here the same stage
objects take the same stamps: a part whose stamps are all complete and clean runs on the
compiled batch path (the message path's numbers; the response bank's within 1e-9, as for a
simulated run), any other part message by message, and the output bag holds the same topics.

The bag is read a chunk at a time as numpy columns (:mod:`rail_adhesion.io.mcap_reader`) and
each part's sensor messages are decoded a topic at a time (one structured view per topic, no
Python per message). The replayed topics go into the output as they were recorded: an input
chunk that holds only replayed topics is copied whole (compressed bytes and message indexes;
the output gives the replayed topics the input's channel ids for that), any other message as
its record's bytes with the header rewritten (channel, sequence); each topic's messages are
the input's, in the input's order.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from types import SimpleNamespace
from typing import NamedTuple

import numpy as np

from rail_adhesion.detection.detector import PartDetector
from rail_adhesion.estimation.load_weigh import vehicle_with_load
from rail_adhesion.estimation.track_matching import (
    SOURCES,
    grid_track,
    load_track_match_config,
    onboard_profile,
)
from rail_adhesion.io import messages as rm
from rail_adhesion.io import topics as t
from rail_adhesion.io.bag import BagError, BagReader, BagWriter, message_class, write_run_info
from rail_adhesion.io.mcap_reader import (
    ChunkInfo,
    RecordBatch,
    chunk_bytes,
    concat_batches,
    ordered_batches,
    ordered_messages,
)
from rail_adhesion.pipeline.engine import EstimateRecord, SimulationRun
from rail_adhesion.pipeline.positioning import feed_fixes, place_outputs, train_position
from rail_adhesion.pipeline.recording import (
    write_estimates,
    write_identification,
    write_outputs,
    write_track_estimate,
)
from rail_adhesion.pipeline.stages import LONGITUDINAL_KINDS, EstimatorStage, SensorMessage
from rail_adhesion.pipeline.stream import (
    PART_SAMPLES,
    Progress,
    RunTally,
    StreamResult,
    _estimate_messages,
    _estimate_part,
    _GuardTail,
    _NeedsMessagePath,
    detect_part,
)
from rail_adhesion.scenario.loader import Scenario

__all__ = ["replay_bag", "track_of_bag"]

#: the sensor topics in the pipeline's kind order, and the readings each carries
READINGS = (
    (t.POSITION.name, ("odometry_chainage", "odometry_speed")),
    (t.WHEELSET_IMU.name, ("wheelset_gyro", "wheelset_accelerometer")),
    (t.BOGIE_IMU.name, ("bogie_gyro", "bogie_accelerometer")),
    (t.SUSPENSION.name, ("suspension_lateral_deflection", "suspension_yaw_deflection")),
)
#: with a speed profile: the longitudinal topics and their (a, b) readings (physics.md §4.6)
LONGITUDINAL = (
    (t.AXLE_SPEED.name, ("axle_tacho", "axle_tacho_variance")),
    (t.REFERENCE_SPEED.name, ("reference_speed", "reference_speed_variance")),
    (t.TRACTION_DEMAND.name, ("traction_demand", "wsp_active")),
)
KIND = {topic: kind for kind, (topic, _) in enumerate(READINGS)}
KIND.update({topic: kind for kind, (topic, _) in zip(LONGITUDINAL_KINDS, LONGITUDINAL,
                                                     strict=True)})


def replay_bag(bag: str | Path, out_dir: str | Path | None, scenario: Scenario,
               topics: Sequence[str] | None = None, start_offset_s: float = 0.0,
               progress: Callable[[Progress], None] | None = None,
               part_samples: int = PART_SAMPLES, batch: bool | None = None,
               track_source: str = "database") -> StreamResult:
    """Replay ``bag`` through the estimator and the detector into the bag ``out_dir`` (None:
    none), ``scenario`` the track database and vehicle (module docstring). ``topics`` to
    replay (default: the sensor topics and the ground truth, those the bag has);
    ``start_offset_s`` skips that much of the bag's start. ``track_source`` "matched" or
    "on_board" (``--no-track-database``): κ and θ_c from the bag's own odometry and
    suspended-mass IMU (:func:`_track_of_bag`), as ``run --engine offline`` takes them."""
    if track_source not in SOURCES:
        raise ValueError(f"track source must be one of {SOURCES} (got {track_source!r})")
    reader = BagReader(bag)
    wanted = list(topics) if topics else [x.name for x in t.REPLAYED_TOPICS]
    recorded = _recorded(reader, bag, wanted)
    track = None if track_source == "database" else _track_of_bag(
        reader, scenario, recorded, start_offset_s, part_samples, track_source)
    if batch is None or batch:
        try:
            return _replay(reader, out_dir, scenario, recorded, start_offset_s, progress,
                           part_samples, True, track)
        except _NeedsMessagePath:
            if out_dir is not None:
                shutil.rmtree(out_dir, ignore_errors=True)
    return _replay(reader, out_dir, scenario, recorded, start_offset_s, progress, part_samples,
                   False, track)


def _recorded(reader: BagReader, bag, wanted: list) -> list:
    """The topics of ``wanted`` that the bag holds (every sensor topic wanted, or BagError)."""
    missing = [x.name for x in t.SENSOR_TOPICS if x.name in wanted and x.name not in reader.topics]
    if missing:
        raise BagError(f"{bag}: no {', '.join(missing)} to replay")
    return [x for x in wanted if x in reader.topics]


def track_of_bag(bag: str | Path, scenario: Scenario, track_source: str,
                 start_offset_s: float = 0.0) -> SimulationRun:
    """The track in use of a replay of ``bag`` from ``start_offset_s`` with ``track_source``
    "matched" or "on_board", built as :func:`replay_bag` builds it (the bag's readings as a
    run: ``run._track`` is (source, track, profile, match)); the ROS replay's nodes take it."""
    if track_source not in SOURCES[1:]:
        raise ValueError(f"track source must be one of {SOURCES[1:]} (got {track_source!r})")
    reader = BagReader(bag)
    wanted = [x.name for x in t.REPLAYED_TOPICS]
    return _track_of_bag(reader, scenario, _recorded(reader, bag, wanted), start_offset_s,
                         PART_SAMPLES, track_source)


def _track_of_bag(reader: BagReader, scenario, recorded, start_offset_s: float,
                  part_samples: int, source: str) -> SimulationRun:
    """The bag's readings as a run whose track in use is ``source``: the on-board profile of
    its odometry and suspended-mass IMU (causal: a cell holds what was measured before it),
    alone or aligning the database (estimation/track_matching.py)."""
    stamps: list[int] = []
    columns: dict[str, list] = {}
    for _raw, part in _parts(reader, recorded, start_offset_s, part_samples):
        if part is None:
            raise BagError(f"{reader.path}: the track from on board needs every sensor at "
                           "every stamp, in order")
        stamps += part[0]
        for name, values in part[1].items():
            columns.setdefault(name, []).append(values)
    readings = {name: np.concatenate(v) for name, v in columns.items()}
    cfg = load_track_match_config()
    profile = onboard_profile(readings["odometry_chainage"], readings["odometry_speed"],
                              readings["bogie_gyro"], readings["bogie_accelerometer"], cfg,
                              float(scenario.vehicle.gravity_mps2))
    track, match = grid_track(source, profile, scenario.database_track, cfg)
    run = _part_run(scenario, stamps, readings)
    run.track_source = source
    run._track = (source, track, profile, match)
    return run


def _replay(reader: BagReader, out_dir, scenario, recorded, start_offset_s, progress,
            part_samples, batch, on_board: SimulationRun | None = None) -> StreamResult:
    track = scenario.database_track if on_board is None else on_board._track[1]
    stage = EstimatorStage(scenario.vehicle, track, None, scenario.sensors.rate_hz)
    load = _first_axle_load(reader) if t.AXLE_LOAD.name in recorded else None
    load_n = None
    if load is not None:  # the load-weigh reading, before any sensor (as the nodes take it)
        load_n = load[0]
        stage.set_axle_load(*load)
    if stage.estimator.config.backend != "numpy":
        batch = False
    detector = PartDetector(vehicle_with_load(scenario.vehicle, load_n), track)
    # the outputs' chainage (§7.14): the fixes on the database, chained without one
    position = train_position(scenario.database_track,
                              "database" if on_board is None else on_board.track_source)
    guard, tally, detections = _GuardTail(stage), RunTally(), []
    total = max(1, sum(reader.message_counts.get(x, 0) for x in recorded))
    bag = BagWriter(out_dir, bulk=True) if out_dir is not None else None
    n_stamps = n_est = part_no = done = 0
    t0_ns = copier = None
    truth_codec = rm.truth_codec()
    try:
        if bag is not None:
            write_run_info(bag, scenario)
            copier = _register_topics(bag, reader, recorded, start_offset_s)
            if on_board is not None:  # /track/estimate: the κ and θ_c in use
                write_track_estimate(bag, on_board)
        for part, stamps in _parts(reader, recorded, start_offset_s, part_samples):
            complete = stamps is not None
            if batch and not complete:
                raise _NeedsMessagePath
            if batch:
                record = _estimate_part(_part_run(scenario, *stamps), stage, guard,
                                        part_no > 0)
            else:
                record = _estimate_messages(_message_groups(part.raw(recorded)), stage)
            outputs = _placed(position, part, detect_part(detector, record))
            snapshots = (stage.identification.drain() if stage.identification is not None
                         else [])
            if snapshots:
                tally.identification = snapshots[-1]
            if t.GROUND_TRUTH.name in recorded:  # the summary's errors, as run tallies them
                truth_ns, truth = _truth_of(part, truth_codec)
                tally.add_errors(truth, truth_ns, record)
            if bag is not None:
                _write_part(bag, part, recorded, record, outputs, copier)
                write_identification(bag, snapshots)
            tally.add_outputs(outputs)
            detections += outputs
            n_est += len(record)
            n_stamps += len(stamps[0]) if complete else 0
            part_no += 1
            done += len(part.records)
            if len(record):
                t0_ns = int(record.t_ns[0]) if t0_ns is None else t0_ns
                if progress is not None:
                    progress(Progress(done / total, float(record.chainage_m[-1]),
                                      (int(record.t_ns[-1]) - t0_ns) * 1e-9))
        outputs = place_outputs(detector.finish(), position)
        if bag is not None:
            write_outputs(bag, outputs)
        tally.add_outputs(outputs)
        detections += outputs
        counts = bag.message_counts if bag is not None else {}
    finally:
        if bag is not None:
            bag.close()
    return StreamResult(n_stamps, n_est, detections, tally, counts, not batch)


class _Part(NamedTuple):
    """A part's records (in log-time order) and the bag's channel id → topic."""

    records: RecordBatch
    names: dict[int, str]
    chunks: list[ChunkInfo]  # the input's chunks read so far (``records.chunk`` indexes it)

    def raw(self, recorded: list) -> dict[str, list[tuple[int, bytes]]]:
        """(log time, CDR) per topic of ``recorded``, in the records' order (the message
        path's input)."""
        raw: dict[str, list] = {x: [] for x in recorded}
        channel, log_ns = self.records.channel.tolist(), self.records.log_ns.tolist()
        for k in range(len(self.records)):
            raw[self.names[channel[k]]].append((log_ns[k], self.records.data(k)))
        return raw

    def rows_of(self, topic: str) -> np.ndarray:
        """Indexes of the records of ``topic``."""
        mask = np.zeros(65536, dtype=bool)  # by channel id (u16)
        mask[[cid for cid, name in self.names.items() if name == topic]] = True
        return np.flatnonzero(mask[self.records.channel])


def _parts(reader: BagReader, recorded: list, start_offset_s: float, part_samples: int
           ) -> Iterator[tuple[_Part, tuple | None]]:
    """The bag in parts of ``part_samples`` stamps (log times; a stamp's messages share one):
    (the part's records, its stamps and readings when every stamp is complete, in order and
    decodable, else None)."""
    codecs = {topic: rm.reading_codec(topic) for topic, _ in (*READINGS, *LONGITUDINAL)}
    names, batches, chunks = ordered_batches(reader.path, recorded)
    first_ns = current = None
    stamps_before = 0  # stamps of the records taken so far
    pending: list[RecordBatch] = []
    part_no = 0
    for batch in batches:
        if first_ns is None and len(batch):
            first_ns = int(batch.log_ns[0])
        if len(batch) and start_offset_s > 0:
            batch = batch.select(np.flatnonzero(batch.log_ns - first_ns >= start_offset_s * 1e9))
        if not len(batch):
            continue
        log_ns = batch.log_ns
        new = np.empty(log_ns.size, dtype=bool)
        new[0] = current is None or int(log_ns[0]) != current
        np.not_equal(log_ns[1:], log_ns[:-1], out=new[1:])
        stamp = stamps_before + np.cumsum(new)  # 1-based stamp number of each record
        current, stamps_before = int(log_ns[-1]), int(stamp[-1])
        part_of = (stamp - 1) // part_samples
        for p in range(part_no, int(part_of[-1])):  # parts that end in this batch
            pending.append(batch.select(np.flatnonzero(part_of == p)))
            yield _columns_of(_Part(concat_batches(pending), names, chunks), recorded, codecs)
            pending = []
        part_no = int(part_of[-1])
        pending.append(batch.select(np.flatnonzero(part_of == part_no)))
    if pending:
        yield _columns_of(_Part(concat_batches(pending), names, chunks), recorded, codecs)


def _columns_of(part: _Part, recorded: list, codecs: dict) -> tuple[_Part, tuple | None]:
    return part, _columns(part, recorded, codecs)


def _first_axle_load(reader: BagReader) -> tuple[float, float] | None:
    """The bag's first load-weigh reading [N] and its variance [N²] (/vehicle/axle_load),
    None without one."""
    for _topic, _log_ns, data in ordered_messages(reader.path, [t.AXLE_LOAD.name]):
        from rclpy.serialization import deserialize_message  # deferred: rclpy

        msg = deserialize_message(data, message_class(t.AXLE_LOAD.type_name))
        return float(msg.load_n), float(msg.variance)
    return None


def _columns(part: _Part, recorded: list, codecs: dict) -> tuple | None:
    """(stamps [ns], readings) when every sensor topic has one message at each position stamp,
    in the same order, all decodable by the fixed-layout codecs (decoded a topic at a time,
    :meth:`~rail_adhesion.io.cdr.MessageCodec.decode_rows`); else None."""
    stamps = None
    readings: dict[str, np.ndarray] = {}
    longitudinal = [x for x in LONGITUDINAL if x[0] in recorded]
    if longitudinal and len(longitudinal) != len(LONGITUDINAL):
        return None  # a part of the longitudinal topics: message by message
    records = part.records
    for topic, names in (*READINGS, *longitudinal):
        codec = codecs[topic]
        rows = part.rows_of(topic) if topic in recorded else np.zeros(0, dtype=np.int64)
        if not rows.size or (records.size[rows] < codec.size_needed).any():
            return None
        values = codec.decode_rows(records.prefix_rows(rows, codec.size_needed,
                                                       codec.columns_needed))
        if values is None:
            return None
        t_ns = values[0].astype(np.int64) * 1_000_000_000 + values[1].astype(np.int64)
        if stamps is None:
            stamps = t_ns
        elif t_ns.shape != stamps.shape or (t_ns != stamps).any():
            return None
        readings[names[0]] = values[2].astype(np.float64)
        readings[names[1]] = values[3].astype(np.float64)
    return stamps.tolist(), readings


def _placed(position, part: _Part, outputs: list) -> list:
    """A part's detector outputs placed by the train's position after the part's readings."""
    if position.config.enabled:
        feed_fixes(position, *_fixes_of(part, rm.fix_codec()))
    return place_outputs(outputs, position)


def _topic_columns(part: _Part, topic, fields, codec) -> tuple[np.ndarray, np.ndarray, list]:
    """(rows, stamps [ns], the other columns) of the part's messages on ``topic``:
    decoded in one view, or message by message through rclpy (``fields``) for a layout the
    codec does not read."""
    records = part.records
    rows = part.rows_of(topic.name)
    if rows.size and not (records.size[rows] < codec.size_needed).any():
        values = codec.decode_rows(records.prefix_rows(rows, codec.size_needed,
                                                       codec.columns_needed))
        if values is not None:
            stamp_ns = values[0].astype(np.int64) * 1_000_000_000 + values[1].astype(np.int64)
            return rows, stamp_ns, list(values[2:])
    from rclpy.serialization import deserialize_message  # deferred: rclpy

    cls = message_class(topic.type_name)
    msgs = [deserialize_message(records.data(k), cls) for k in rows.tolist()]
    stamp_ns = np.array([m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec
                         for m in msgs], dtype=np.int64)
    return rows, stamp_ns, [np.array([getattr(m, f) for m in msgs]) for f in fields]


def _fixes_of(part: _Part, codec) -> tuple:
    """(stamps [ns], odometry, latitude, longitude) of the part's /train/position messages in
    stamp order."""
    _, t_ns, columns = _topic_columns(part, t.POSITION, rm.FIX_FIELDS, codec)
    order = np.argsort(t_ns, kind="stable")
    return (t_ns[order], *(np.asarray(c, dtype=np.float64)[order] for c in columns))


def _truth_of(part: _Part, codec) -> tuple[np.ndarray, SimpleNamespace]:
    """The part's ground truth as the summary's tally reads it: (log times [ns], the
    :data:`~rail_adhesion.io.messages.SUMMARY_TRUTH_FIELDS` as arrays)."""
    records = part.records
    rows, _, columns = _topic_columns(part, t.GROUND_TRUTH, rm.SUMMARY_TRUTH_FIELDS, codec)
    order = np.argsort(records.log_ns[rows], kind="stable")
    truth = SimpleNamespace(**{f: np.asarray(c)[order] for f, c in zip(
        rm.SUMMARY_TRUTH_FIELDS, columns, strict=True)})
    return records.log_ns[rows][order], truth


def _part_run(scenario, stamps: list, readings: dict) -> SimulationRun:
    run = SimulationRun(scenario, None, readings)
    if "reference_speed_variance" in readings:  # what the messages carry (as the node reads)
        run.sensor_variances["reference_speed"] = float(readings["reference_speed_variance"][0])
    run._stamps_ns = stamps
    return run


def _message_groups(raw: dict) -> list[list[SensorMessage]]:
    """A part's sensor messages as the estimator node orders them: by stamp, then kind."""
    codecs = {topic: rm.reading_codec(topic) for topic, _ in (*READINGS, *LONGITUDINAL)}
    msgs = []
    for topic, _ in (*READINGS, *LONGITUDINAL):
        cls = None
        for _, data in raw.get(topic, []):
            v = codecs[topic].decode(data)
            if v is None:  # another layout (e.g. another frame id): the full deserialiser
                from rclpy.serialization import deserialize_message

                cls = cls or message_class(t.BY_NAME[topic].type_name)
                v = codecs[topic].values_of(deserialize_message(data, cls))
            msgs.append(SensorMessage(KIND[topic], v[0] * 1_000_000_000 + v[1], v[2], v[3]))
    msgs.sort(key=lambda m: (m.t_ns, m.kind))
    groups: list[list[SensorMessage]] = []
    for m in msgs:
        if groups and groups[-1][0].t_ns == m.t_ns:
            groups[-1].append(m)
        else:
            groups.append([m])
    return groups


def _register_topics(bag: BagWriter, reader: BagReader, recorded: list,
                     start_offset_s: float) -> _ChunkCopier | None:
    """The output's topics: the replayed ones, then the estimator's and the detector's. When
    the replayed topics are the input's channels 1..n they keep those ids (in that order),
    so that the input's chunks that hold only them can be copied whole (:class:`_ChunkCopier`;
    not with ``start_offset_s``, which cuts chunks); else in ``recorded`` order."""
    ids = reader.channel_ids
    same = (start_offset_s <= 0 and all(len(ids[x]) == 1 for x in recorded)
            and sorted(ids[x][0] for x in recorded) == list(range(1, len(recorded) + 1)))
    order = sorted(recorded, key=lambda x: ids[x][0]) if same else recorded
    for name in (*order, *(x.name for x in t.ESTIMATE_TOPICS)):
        bag.add_topic(name)
    if not same or any(bag.channel_id(x) != ids[x][0] for x in recorded):
        return None
    return _ChunkCopier(reader.path, {ids[x][0] for x in recorded})


class _ChunkCopier:
    """Copies the input's chunks that hold only replayed topics into the output as they are
    (compressed bytes and message indexes: no decoding, no re-encoding, no compression), each
    once, when the first part that has its messages is written."""

    def __init__(self, path: Path, channel_ids: set[int]) -> None:
        self.path = path
        self.channel_ids = frozenset(channel_ids)
        self.whole: list[bool] = []  # per input chunk read: copied whole
        self.copied: set[int] = set()

    def write(self, bag: BagWriter, part: _Part) -> np.ndarray:
        """Copy the part's whole chunks not copied yet; which of its records they hold."""
        for info in part.chunks[len(self.whole):]:
            self.whole.append(info.only_messages and bool(info.channels)
                              and info.channels <= self.channel_ids)
        held = np.asarray(self.whole, dtype=bool)[part.records.chunk]
        for c in np.unique(part.records.chunk[held]).tolist():
            if c not in self.copied:
                index = part.chunks[c].index
                bag.copy_chunk(part.names, *chunk_bytes(self.path, index), index)
                self.copied.add(c)
        return held


def _write_part(bag: BagWriter, part: _Part, recorded: list, record: EstimateRecord,
                outputs: list, copier: _ChunkCopier | None) -> None:
    """The part's input records copied as they are — the input's chunks that hold only
    replayed topics whole, the other records a topic at a time, in ``recorded`` order, as the
    ROS replay's recorder files them by topic — then the estimates and the detector's
    outputs."""
    records = part.records
    held = copier.write(bag, part) if copier is not None else np.zeros(len(records), bool)
    rank = np.full(max(part.names, default=0) + 1, len(recorded), dtype=np.int64)
    for cid, name in part.names.items():
        if name in recorded:
            rank[cid] = recorded.index(name)
    rows = np.flatnonzero(~held)
    bag.write_records(part.names,
                      records.take(rows[np.argsort(rank[records.channel[rows]], kind="stable")]))
    write_estimates(bag, record)
    write_outputs(bag, outputs)
