"""The offline engine as a stream: simulate → estimate → detect → record, a few seconds of
samples at a time, so that memory does not grow with the route.

Every stage carries its state from one part to the next and computes each part as the whole
run would: the simulator integrates on from its state (``Simulator.take``; a speed profile's
simulator integrates the run once and hands it out in parts), every sensor's
noise stream draws on (``SensorSuite.measure``), the estimator's compiled batch goes on from
its filter, auto-zero, pseudo-measurement clock and response bank (``run_batch(resume=True)``),
the detector bins each part and keeps the last, unfinished bin for the next
(:class:`~rail_adhesion.detection.detector.PartDetector`), and the recorder appends each
part's messages to the open bag. The numbers are the whole-run engine's
(:func:`rail_adhesion.pipeline.engine.run_offline`) bit for bit (tests/test_stream.py): every
sum runs in the same order in parts as over the whole run (cumulative sums go on from the
previous part's totals, the response bank's products are formed row by row). A run whose
stream the batch path cannot take (a fault-guard verdict, a non-finite estimate) starts again
on the message-by-message path, itself a stream.

What the summary needs is accumulated on the way (:class:`RunTally`): the estimate errors per
segment against the truth of the same samples, and the last message of every event.
"""

from __future__ import annotations

import math
import shutil
import threading
from collections.abc import Callable, Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

import numpy as np

from rail_adhesion.detection.detector import AdhesionEvent, PartDetector
from rail_adhesion.estimation.load_weigh import vehicle_with_load
from rail_adhesion.io import topics
from rail_adhesion.io.bag import BagWriter, write_run_info
from rail_adhesion.pipeline.engine import (
    EstimateRecord,
    SimulationRun,
    _estimate_batch,
    _sensor_columns,
    longitudinal_readings,
    sample_stamps_ns,
    sensor_messages,
)
from rail_adhesion.pipeline.positioning import feed_fixes, fix_latlon, place_outputs, train_position
from rail_adhesion.pipeline.recording import (
    PartRecorder,
    axle_load_blobs_at,
    write_identification,
    write_outputs,
)
from rail_adhesion.pipeline.stages import EstimatorStage
from rail_adhesion.scenario.loader import Scenario
from rail_adhesion.sim.longitudinal import simulator_for
from rail_adhesion.sim.sensors import SensorSuite, load_weigh

__all__ = ["PART_SAMPLES", "Progress", "RunTally", "StreamResult", "run_stream"]

#: samples per part: ≈ 8 s at 500 Hz, a few MB of arrays, and few enough parts that their
#: fixed cost (≈ 1 ms each) stays small
PART_SAMPLES = 4096

SEGMENTS = ((0, "straight"), (1, "transition"), (2, "curve"))


class Progress(NamedTuple):
    """Where a streamed run is: fraction of the samples done, chainage [m], simulated time
    [s]."""

    fraction: float
    chainage_m: float
    simulated_s: float


@dataclass
class RunTally:
    """The summary's figures, accumulated part by part: squared estimate errors of F_y and
    M_z per segment (samples without flange contact), the flange samples, and the latest
    message of each event id."""

    sum_sq: np.ndarray = field(default_factory=lambda: np.zeros((3, 2)))
    count: np.ndarray = field(default_factory=lambda: np.zeros(3, dtype=np.int64))
    flange: int = 0
    scored: int = 0
    events: dict = field(default_factory=dict)
    identification: tuple | None = None  # the last (stamp, Identification, in use)
    # the detector's creep-coefficient scale and bank offset at the run's end
    # (docs/detection.md "The creep coefficient identified on line")
    creep_scale: tuple | None = None

    def add_errors(self, truth, t_ns: np.ndarray, estimates: EstimateRecord) -> None:
        """The errors of the part's estimates against the truth at the same stamps."""
        if len(estimates) == 0:
            return
        k = np.searchsorted(t_ns, estimates.t_ns)
        k = k[(k < t_ns.size)]
        hit = t_ns[k] == estimates.t_ns[:k.size]
        k = k[hit]
        e_f = estimates.lateral_force_n[:hit.size][hit] - truth.lateral_force_n[k]
        e_m = estimates.yaw_moment_nm[:hit.size][hit] - truth.yaw_moment_nm[k]
        ok = truth.flange_force_n[k] == 0.0
        seg = truth.segment[k]
        for s, _ in SEGMENTS:
            sel = ok & (seg == s)
            self.sum_sq[s] += (float(np.sum(e_f[sel] ** 2)), float(np.sum(e_m[sel] ** 2)))
            self.count[s] += int(sel.sum())
        self.flange += int((~ok).sum())
        self.scored += int(k.size)

    def add_outputs(self, outputs: list) -> None:
        for d in outputs:
            if isinstance(d, AdhesionEvent):
                self.events[d.event_id] = d

    def rms_errors(self) -> list[tuple[str, float, float]]:
        """(segment name, RMS F_y error [N], RMS M_z error [N m]) of every segment scored."""
        return [(label, math.sqrt(self.sum_sq[s, 0] / self.count[s]),
                 math.sqrt(self.sum_sq[s, 1] / self.count[s]))
                for s, label in SEGMENTS if self.count[s] > 0]

    @property
    def flange_fraction(self) -> float:
        return self.flange / self.scored if self.scored else 0.0

    def final_events(self) -> list:
        return [self.events[k] for k in sorted(self.events)]


@dataclass
class StreamResult:
    """What a streamed run leaves: samples, estimates, the detector's outputs (states and
    events, in publication order: a few hundred per 10 km), the summary's tally and the bag's
    message counts."""

    samples: int
    estimates: int
    detections: list
    tally: RunTally
    message_counts: dict
    message_path: bool

    @property
    def events(self) -> list:
        return [d for d in self.detections if isinstance(d, AdhesionEvent)]


class _NeedsMessagePath(Exception):
    """A part the batch path cannot take: the run starts again message by message."""


def run_stream(scenario: Scenario, out_dir: str | Path | None, estimator_config=None,
               detector_config=None, progress: Callable[[Progress], None] | None = None,
               part_samples: int = PART_SAMPLES, batch: bool | None = None,
               on_part: Callable | None = None, background: bool = False,
               observer=None) -> StreamResult:
    """Simulate, estimate, detect and record ``scenario`` part by part (module docstring) into
    the bag ``out_dir`` (None: no bag). ``batch`` as for
    :func:`rail_adhesion.pipeline.engine.estimate` (None: the compiled batch path when the
    stream allows it). ``on_part(simulation, estimates)`` sees every part (tests).
    ``background``: the bag's chunks are compressed and written on a second thread while the
    next part is computed (zstd, the CRC and the file write release the GIL: the command's
    wall time on two cores; the same bytes). ``observer`` (the scores of ``evaluate``,
    evaluation/stream_scores.py) is told ``begin(scenario)`` at each start,
    ``part(simulation, estimates, position, outputs)`` after each part's outputs are placed
    (``position``: the train's position tracker fed with the part's readings) and
    ``finish(outputs)`` with the detector's last ones."""
    if batch is None or batch:
        try:
            return _stream(scenario, out_dir, estimator_config, detector_config, progress,
                           part_samples, True, on_part, background, observer)
        except _NeedsMessagePath:
            if out_dir is not None:
                shutil.rmtree(out_dir, ignore_errors=True)
    return _stream(scenario, out_dir, estimator_config, detector_config, progress,
                   part_samples, False, on_part, background, observer)


def _stream(scenario, out_dir, estimator_config, detector_config, progress, part_samples,
            batch, on_part, background, observer) -> StreamResult:
    parts = _Parts(scenario, part_samples, ahead=background)
    if observer is not None:
        observer.begin(scenario)
    try:  # whatever stops the run (an interrupt while the estimator is built too)
        return _stream_parts(parts, scenario, out_dir, estimator_config, detector_config,
                             progress, batch, on_part, background, observer)
    finally:
        parts.close()


def _stream_parts(parts, scenario, out_dir, estimator_config, detector_config, progress,
                  batch, on_part, background, observer) -> StreamResult:
    longitudinal = parts.longitudinal
    # what the train knows: the nominal vehicle at the load-weigh reading (published at the
    # first stamp, before any sensor), the database track
    lw = load_weigh(scenario)
    stage = EstimatorStage(scenario.vehicle, scenario.database_track, estimator_config,
                           scenario.sensors.rate_hz)
    stage.set_axle_load(lw.load_n, lw.variance_n2)
    if stage.estimator.config.backend != "numpy":
        batch = False
    detector = PartDetector(vehicle_with_load(scenario.vehicle, lw.load_n),
                            scenario.database_track, detector_config)
    position = train_position(scenario.database_track)  # the outputs' chainage (§7.14)
    tally = RunTally()
    detections: list = []
    guard = _GuardTail(stage)
    bag = BagWriter(out_dir, bulk=True, background=background) if out_dir is not None else None
    recorder = PartRecorder(bag) if bag is not None else None
    n_total, n_est, part_no, first = parts.n_samples, 0, 0, 0
    try:
        if bag is not None:
            write_run_info(bag, scenario)
            extra = topics.LONGITUDINAL_TOPICS if longitudinal else ()
            for topic in (*topics.SIMULATOR_TOPICS, topics.AXLE_LOAD, *extra,
                          *topics.ESTIMATE_TOPICS):
                bag.add_topic(topic)
        parts.encode_with(recorder.encode_simulation if recorder is not None else None)
        for part, t_ns, encoded in parts:
            truth = part.truth
            if batch:
                record = _estimate_part(part, stage, guard, part_no > 0)
            else:
                record = _estimate_messages(sensor_messages(part), stage)
            outputs = _placed(position, part, t_ns, detect_part(detector, record))
            snapshots = (stage.identification.drain() if stage.identification is not None
                         else [])
            if snapshots:
                tally.identification = snapshots[-1]
            if bag is not None:
                _write_part(recorder, part, t_ns, encoded, record, outputs, lw, first)
                write_identification(bag, snapshots)
            tally.add_errors(truth, np.asarray(t_ns, dtype=np.int64), record)
            tally.add_outputs(outputs)
            detections += outputs
            if observer is not None:
                observer.part(part, record, position, outputs)
            n_est += len(record)
            first += len(truth)
            part_no += 1
            if on_part is not None:
                on_part(part, record)
            if progress is not None:
                progress(Progress(first / max(n_total, 1), float(truth.chainage_m[-1]),
                                  float(truth.t_s[-1])))
        outputs = place_outputs(detector.finish(), position)
        tally.creep_scale = (detector.detector.creep_scale, detector.detector.bank_offset)
        if bag is not None:
            write_outputs(bag, outputs)
        tally.add_outputs(outputs)
        detections += outputs
        if observer is not None:
            observer.finish(outputs)
        counts = bag.message_counts if bag is not None else {}
    finally:
        parts.close()  # before the bag: the part in the making may be encoding into it
        if bag is not None:
            bag.close()
    return StreamResult(n_total, n_est, detections, tally, counts, not batch)


class _Parts:
    """The simulator's and the sensors' parts of a run, in order (the simulator integrates on
    from its state, the sensors' random streams draw on). ``ahead``: each next part is made on
    a second thread while the caller works on this one (the compiled integration releases the
    GIL): the same parts, in the same
    order, made by one thread at a time; the first is started at once, so that its
    integration (and the compiled loops' loading) goes on while the caller sets up the
    estimator and the bag. Each part comes with its simulation topics encoded by the function
    given to :meth:`encode_with` (once the bag's topics are registered, so that their channel
    ids are the serial run's: the thread waits for that before it encodes)."""

    def __init__(self, scenario: Scenario, part_samples: int, ahead: bool) -> None:
        self.scenario, self.part_samples = scenario, part_samples
        self.simulator = simulator_for(scenario)
        self.n_samples = self.simulator.n_samples
        self.sensors = SensorSuite.from_scenario(scenario)
        specs = dict(self.sensors.specs)
        self.longitudinal = scenario.varying_speed  # tachometer, reference speed (§4.6)
        if self.longitudinal:
            specs.update(self.sensors.longitudinal_specs)
        self.variances = {name: spec.white_std**2 for name, spec in specs.items()}
        self._encode: Callable | None = None
        self._ready = threading.Event()
        self._pool = ThreadPoolExecutor(1, thread_name_prefix="simulator") if ahead else None
        self._next = self._pool.submit(self._make) if ahead else None

    def encode_with(self, encode: Callable | None) -> None:
        """``encode(part, stamps)``: what comes with each part (None: nothing)."""
        self._encode = encode
        self._ready.set()

    def _make(self) -> tuple[SimulationRun, list, object] | None:
        if self.simulator.done:
            return None
        truth = self.simulator.take(self.part_samples)
        readings = self.sensors.measure(truth)
        if self.longitudinal:  # the random streams go on from part to part
            readings.update(longitudinal_readings(self.sensors, truth))
        part = SimulationRun(self.scenario, truth, readings, self.variances)
        t_ns = sample_stamps_ns(part)
        self._ready.wait()
        encode = self._encode
        return part, t_ns, (encode(part, t_ns) if encode is not None else None)

    def __iter__(self) -> Iterator[tuple[SimulationRun, list, object]]:
        while True:
            if self._next is None:
                item = self._make()
            else:
                item = self._next.result()  # raises what the thread raised
                if item is not None:
                    self._next = self._pool.submit(self._make)
            if item is None:
                return
            yield item

    def close(self) -> None:
        """Wait for the part in the making (a run that stopped early)."""
        if self._pool is not None:
            self._ready.set()  # a run that stopped before its bag was set up: no encoding
            self._pool.shutdown(wait=True, cancel_futures=True)


def _placed(position, part: SimulationRun, t_ns: list, outputs: list) -> list:
    """A part's detector outputs placed by the train's position after the part's readings."""
    if position.config.enabled:
        feed_fixes(position, t_ns, part.readings["odometry_chainage"], *fix_latlon(part))
    return place_outputs(outputs, position)


def detect_part(detector: PartDetector, record: EstimateRecord) -> list:
    """The detector's outputs for one part's estimates (the whole run's detector, fed in
    parts)."""
    return detector.add(record.t_ns * 1e-9, record.chainage_m, record.lateral_force_n,
                        record.yaw_moment_nm, record.creepage_lateral,
                        record.creepage_longitudinal_left, record.force_covariance,
                        record.response_log_likelihood, record.response_nis,
                        record.longitudinal, record.valid)


def _write_part(recorder: PartRecorder, part: SimulationRun, t_ns: list, encoded,
                record: EstimateRecord, outputs: list, lw, first: int) -> None:
    """The part's load-weigh readings (``lw`` at the run's samples ``first``.. of the part),
    its simulation topics (per sample, in the recorder's topic order), its estimates, then the
    detector's outputs."""
    bag = recorder.bag
    loads = range((-first) % lw.every, len(t_ns), lw.every)  # (first + k) % every == 0
    if loads:
        stamps = [t_ns[k] for k in loads]
        bag.write_many(topics.AXLE_LOAD.name, stamps, axle_load_blobs_at(lw, stamps))
    recorder.write_encoded(encoded, t_ns)  # encoded with the part (_Parts)
    recorder.estimates(record)
    write_outputs(recorder.bag, outputs)


class _GuardTail:
    """The fault guard's predicate on a stream in parts: each part is checked together with
    enough of the previous one's last samples that a step or a stuck run across the join is
    seen as in the whole run (a stuck run needs ``stuck_min_samples`` and the stuck
    duration)."""

    def __init__(self, stage) -> None:
        self.guard = stage.guard
        cfg = self.guard.config
        self.keep = int(cfg.stuck_min_samples) + 2
        self._stuck_s = float(cfg.stuck_duration_s)
        self._tail: tuple | None = None

    def accepts(self, t_ns: list, columns: dict) -> bool:
        if self._tail is not None:
            tail_t, tail_cols = self._tail
            t_all = list(tail_t) + list(t_ns)
            cols = {k: (np.concatenate([tail_cols[k][0], a]), np.concatenate([tail_cols[k][1], b]))
                    for k, (a, b) in columns.items()}
        else:
            t_all, cols = list(t_ns), columns
        ok = self.guard.accepts_unchanged(t_all, cols)
        if len(t_all) >= 2:
            dt_s = (t_all[-1] - t_all[0]) * 1e-9 / (len(t_all) - 1)
            keep = max(self.keep, math.ceil(self._stuck_s / max(dt_s, 1e-9)) + 2)
        else:
            keep = self.keep
        self._tail = (t_all[-keep:], {k: (np.asarray(a)[-keep:], np.asarray(b)[-keep:])
                                      for k, (a, b) in cols.items()})
        return ok


def _estimate_part(part: SimulationRun, stage, guard: _GuardTail, resume: bool
                   ) -> EstimateRecord:
    """One part on the compiled batch path, going on from the previous part."""
    if not guard.accepts(sample_stamps_ns(part), _sensor_columns(part)):
        raise _NeedsMessagePath
    if len(sample_stamps_ns(part)) < (1 if resume else 2):
        raise _NeedsMessagePath
    record = _estimate_batch(part, stage, resume=resume, checked=True)
    if record is None:
        raise _NeedsMessagePath
    return record


def _estimate_messages(groups, stage) -> EstimateRecord:
    """One part's stamps (lists of sensor messages) one by one through the estimator node's
    stage."""
    stamps, outs = [], []
    for group in groups:
        out = stage.feed_group(group)
        if out is not None:
            stamps.append(group[0].t_ns)
            outs.append(out)
    return EstimateRecord.from_estimates(stamps, outs)
