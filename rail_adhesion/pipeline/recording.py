"""Write a run's values to a bag as the pipeline's messages (offline engine's recorder).

The fixed-layout topics (sensors, position, ground truth, creep-force estimates) are encoded in
batch with :mod:`rail_adhesion.io.cdr` from the run's arrays, using the messages that
:mod:`rail_adhesion.io.messages` builds — the nodes' conversions — as templates, so the offline
bag decodes to the same message contents as the ROS engine's. The adhesion states and events are
encoded in batch too, from their own layout (zeroed padding). Messages are written in the
same order as before: per sample the wheelset IMU, suspended-mass IMU, deflection, position,
the position as a GNSS fix and ground truth.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from functools import partial
from pathlib import Path

import numpy as np

from rail_adhesion.detection.detector import AdhesionEvent
from rail_adhesion.io import cdr, topics
from rail_adhesion.io import messages as rm
from rail_adhesion.io.bag import BagWriter, write_run_info
from rail_adhesion.io.stamps import seconds_to_ns
from rail_adhesion.pipeline.engine import (
    EstimateRecord,
    PipelineRun,
    SimulationRun,
    sample_stamps_ns,
    track_in_use,
)
from rail_adhesion.pipeline.positioning import fix_latlon


def simulation_blobs(run: SimulationRun, stamps_ns: list[int] | None = None
                     ) -> dict[str, list[bytes]]:
    """CDR of every sample's sensor, position and ground-truth message, per topic."""
    return {topic: cdr.split_blobs(rows)
            for topic, rows in simulation_rows(run, stamps_ns).items()}


def simulation_rows(run: SimulationRun, stamps_ns: list[int] | None = None,
                    lo: int = 0, hi: int | None = None, with_truth: bool = True
                    ) -> dict[str, np.ndarray]:
    """:func:`simulation_blobs` as one (m, size) uint8 array per topic (a message per row),
    for samples ``lo``..``hi``-1 (default: all); without the ground truth if not ``with_truth``.
    The simulator node publishes these rows too."""
    t_ns = sample_stamps_ns(run) if stamps_ns is None else stamps_ns
    hi = len(t_ns) if hi is None else hi
    n = hi - lo
    out = {}
    for name, (template, columns) in simulation_columns(run, t_ns, lo, hi, with_truth).items():
        out[name] = (cdr.encode_rows(template(), columns, n)
                     if n > 0 or name != topics.GROUND_TRUTH.name  # no sample for its template
                     else np.zeros((0, 0), dtype=np.uint8))
    return out


def simulation_columns(run: SimulationRun, t_ns: list[int], lo: int, hi: int,
                       with_truth: bool = True) -> dict[str, tuple[Callable, dict]]:
    """Per topic of :func:`simulation_rows`, in its order: (a function building the message
    template, the columns of samples ``lo``..``hi``-1 for :func:`rail_adhesion.io.cdr.
    encode_rows`). The templates hold a run's constants only (frame ids, variances, the
    track's name): every per-sample field is a column."""
    var = run.sensor_variances
    track = run.scenario.database_track  # what the train's database says
    r = {k: v[lo:hi] for k, v in run.readings.items()}
    stamp = cdr.stamp_columns(t_ns[lo:hi])
    out: dict[str, tuple[Callable, dict]] = {}
    for topic, frame, gyro, accel in (
            (topics.WHEELSET_IMU, rm.FRAME_WHEELSET, "wheelset_gyro", "wheelset_accelerometer"),
            (topics.BOGIE_IMU, rm.FRAME_BOGIE, "bogie_gyro", "bogie_accelerometer")):
        out[topic.name] = (partial(rm.imu_message, 0, frame, 0.0, 0.0, var[gyro], var[accel]),
                           {**stamp, "angular_velocity.z": r[gyro],
                            "linear_acceleration.y": r[accel]})
    out[topics.SUSPENSION.name] = (
        partial(rm.deflection_message, 0, 0.0, 0.0, var["suspension_lateral_deflection"],
                var["suspension_yaw_deflection"]),
        {**stamp, "lateral_m": r["suspension_lateral_deflection"],
         "yaw_rad": r["suspension_yaw_deflection"]})
    position = position_columns(run, lo, hi)
    out[topics.POSITION.name] = (
        partial(rm.position_message, 0, 0.0, 0.0, track, var["odometry_chainage"],
                var["odometry_speed"]), {**stamp, **position})
    out[topics.FIX.name] = (
        partial(rm.fix_message, 0, 0.0, 0.0, var["odometry_chainage"]),
        {**stamp, "latitude": position["latitude_deg"], "longitude": position["longitude_deg"]})
    if "axle_tacho" in r:
        out.update(longitudinal_columns(run, stamp, r, lo, hi))
    if not with_truth:
        return out
    truth = run.truth
    columns = {**stamp, **{f: getattr(truth, c)[lo:hi] for f, c in rm.TRUTH_FIELDS.items()}}
    for side in ("left", "right"):
        for f, c in rm.WHEEL_FIELDS.items():
            columns[f"{side}.{f}"] = getattr(truth, c.format(side=side))[lo:hi]
    out[topics.GROUND_TRUTH.name] = (partial(_truth_template, truth, lo), columns)
    return out


def _truth_template(truth, k: int):
    """The ground-truth message of sample ``k`` (every field of it a column but the frame)."""
    return rm.truth_message(0, truth.sample(k))


def longitudinal_rows(run: SimulationRun, stamp: dict, r: dict, lo: int, hi: int
                      ) -> dict[str, np.ndarray]:
    """/wheelset/tacho, /train/reference_speed and /vehicle/demand rows of a run with a speed
    profile (physics.md §4.6): the two sensors' readings and the control system's demand."""
    return {name: cdr.encode_rows(template(), columns, hi - lo)
            for name, (template, columns) in longitudinal_columns(run, stamp, r, lo, hi).items()}


def longitudinal_columns(run: SimulationRun, stamp: dict, r: dict, lo: int, hi: int
                         ) -> dict[str, tuple[Callable, dict]]:
    """:func:`longitudinal_rows` as (template function, columns) per topic."""
    var, truth = run.sensor_variances, run.truth
    return {
        topics.AXLE_SPEED.name: (
            partial(rm.axle_speed_message, 0, 0.0, var["axle_tacho"]),
            {**stamp, "angular_velocity_radps": r["axle_tacho"]}),
        topics.REFERENCE_SPEED.name: (
            partial(rm.reference_speed_message, 0, 0.0, var["reference_speed"]),
            {**stamp, "speed_mps": r["reference_speed"]}),
        topics.TRACTION_DEMAND.name: (
            partial(rm.traction_demand_message, 0, 0.0, False),
            {**stamp, "force_n": truth.traction_demand_n[lo:hi],
             "wsp_active": truth.wsp_active[lo:hi] != 0}),
    }


def position_columns(run: SimulationRun, lo: int = 0, hi: int | None = None
                     ) -> dict[str, np.ndarray]:
    """/train/position fields of samples ``lo``..``hi``-1: the odometry, what the track
    database says at the odometry chainage, and the fix — with a scenario ``positioning``
    block the GNSS one (true position + the receiver's error), else the database's."""
    r = run.readings
    hi = len(r["odometry_chainage"]) if hi is None else hi
    x = np.asarray(r["odometry_chainage"][lo:hi], dtype=float)
    _, _, heading, kappa, cant = rm.position_track_values(x, run.scenario.database_track)
    lat, lon = fix_latlon(run, lo, hi)
    return {"chainage_m": x, "speed_mps": r["odometry_speed"][lo:hi], "latitude_deg": lat,
            "longitude_deg": lon, "heading_deg": heading, "curvature_per_m": kappa,
            "cant_rad": cant}


#: samples encoded and written at a time: the rows of a block (≈ 1.1 kB a sample) stay small
#: enough to be reused from the heap instead of mapped fresh (cold memory doubled the cost)
WRITE_BLOCK_SAMPLES = 8192


def write_simulation(bag: BagWriter, run: SimulationRun) -> int:
    """Sensor topics, position and ground truth of every sample; returns the message count."""
    extra = topics.LONGITUDINAL_TOPICS if "axle_tacho" in run.readings else ()
    for topic in (*topics.SIMULATOR_TOPICS, *extra):
        bag.add_topic(topic)
    t_ns = sample_stamps_ns(run)
    names = [topics.WHEELSET_IMU.name, topics.BOGIE_IMU.name, topics.SUSPENSION.name,
             topics.POSITION.name, topics.FIX.name, *(t.name for t in extra),
             topics.GROUND_TRUTH.name]
    loads = axle_load_blobs(run, t_ns)
    if loads:
        bag.add_topic(topics.AXLE_LOAD)
    for lo in range(0, len(t_ns), WRITE_BLOCK_SAMPLES):
        hi = min(lo + WRITE_BLOCK_SAMPLES, len(t_ns))
        # a block's load-weigh messages ahead of its samples: the first precedes every sensor
        block = [(t, b) for k, t, b in loads if lo <= k < hi]
        if block:
            bag.write_many(topics.AXLE_LOAD.name, [t for t, _ in block], [b for _, b in block])
        rows = simulation_rows(run, t_ns, lo, hi)
        bag.write_rows(names, t_ns[lo:hi], [rows[name] for name in names])
    return len(names) * len(t_ns) + len(loads)


def axle_load_blob(load, t_ns: int) -> bytes:
    """CDR of one /vehicle/axle_load message of a :class:`~rail_adhesion.sim.sensors.LoadWeigh`
    (the simulator node publishes these bytes too)."""
    return axle_load_blobs_at(load, [t_ns])[0]


def axle_load_blobs_at(load, t_ns: list[int]) -> list[bytes]:
    """:func:`axle_load_blob` at each stamp of ``t_ns``, encoded as one batch (one template:
    only the stamp changes)."""
    if not t_ns:
        return []
    template = rm.axle_load_message(0, load.load_n, load.variance_n2)
    return cdr.split_blobs(cdr.encode_rows(template, cdr.stamp_columns(t_ns), len(t_ns)))


def axle_load_blobs(run: SimulationRun, t_ns: list[int]) -> list[tuple[int, int, bytes]]:
    """(sample index, stamp, CDR) of each /vehicle/axle_load message of the run (none when
    the run has no load-weigh signal)."""
    lw = run.load_weigh
    if lw is None:
        return []
    ks = list(lw.sample_indices(len(t_ns)))
    stamps = [t_ns[k] for k in ks]
    return list(zip(ks, stamps, axle_load_blobs_at(lw, stamps), strict=True))


def _estimate_groups(estimates: EstimateRecord) -> list[tuple[np.ndarray, np.ndarray]]:
    """CDR of the CreepForceEstimate messages (``ros_messages.estimate_message`` contents),
    encoded per distinct ``last_sensor`` (the only field of variable length): (indexes of the
    estimates, their messages as (m, size) uint8 rows) per sensor name."""
    n = len(estimates)
    if n == 0:
        return []
    t_ns = estimates.t_ns
    columns = estimate_columns(estimates)
    sensors = estimates.sensor
    names = list(dict.fromkeys(sensors))
    groups = []
    for name in names:
        rows = (np.arange(n) if len(names) == 1
                else np.flatnonzero(np.array(sensors, dtype=object) == name))
        template = rm.estimate_message(estimates.estimate_at(int(rows[0])), int(t_ns[rows[0]]))
        part = {k: np.asarray(v) if len(names) == 1 else np.asarray(v)[rows]
                for k, v in columns.items()}
        groups.append((rows, cdr.encode_rows(template, part, rows.size)))
    return groups


def estimate_columns(estimates: EstimateRecord) -> dict[str, np.ndarray]:
    """The CreepForceEstimate columns of a record (every field but the frame id and
    ``last_sensor``; without a longitudinal channel its fields are the template's NaN)."""
    n = len(estimates)
    nis = np.where(np.isfinite(estimates.nis), estimates.nis, 0.0)
    columns = {
        **cdr.stamp_columns(estimates.t_ns), "chainage_m": estimates.chainage_m,
        "lateral_force_n": estimates.lateral_force_n, "yaw_moment_nm": estimates.yaw_moment_nm,
        "covariance": estimates.force_covariance.reshape(n, 4),
        "creepage_y": estimates.creepage_lateral,
        "creepage_x_left": estimates.creepage_longitudinal_left,
        "state": estimates.state, "state_variance": estimates.state_variance,
        "nis": nis, "nis_dof": estimates.nis_dof.astype(np.uint32),
        "response_log_likelihood": estimates.response_log_likelihood,
        "response_nis": estimates.response_nis,
        "healthy": (np.ones(n, dtype=bool) if estimates.valid is None
                    else np.asarray(estimates.valid, dtype=bool)),
    }
    lon = estimates.longitudinal
    if lon is not None:  # the longitudinal channel (else the template's NaN)
        columns.update(zip(rm.LONGITUDINAL_FIELDS[:5], lon[:, :5].T, strict=True))
        columns["wsp_active"] = lon[:, 5] != 0.0
    return columns


def estimate_blobs(estimates: EstimateRecord) -> list[bytes]:
    """CDR of each CreepForceEstimate message, in the record's order."""
    blobs: list[bytes] = [b""] * len(estimates)
    for rows, encoded in _estimate_groups(estimates):
        for i, blob in zip(rows.tolist(), cdr.split_blobs(encoded), strict=True):
            blobs[i] = blob
    return blobs


def write_detections(bag: BagWriter, estimates: EstimateRecord, detections: list) -> int:
    """Creep-force estimates, adhesion states and events, as the estimator and detector
    nodes publish them (ROS engine) — the same conversions, so the same messages."""

    for topic in topics.ESTIMATE_TOPICS:
        bag.add_topic(topic)
    write_estimates(bag, estimates)
    write_outputs(bag, detections)
    return len(estimates) + len(detections)


def write_estimates(bag: BagWriter, estimates: EstimateRecord) -> None:
    """The creep-force estimate messages of a record (of a whole run or of a part)."""
    groups = _estimate_groups(estimates)
    if len(groups) == 1:  # one sensor name (the batch path): fixed-size rows
        bag.write_rows([topics.CREEP_FORCES.name], estimates.t_ns.tolist(), [groups[0][1]])
    elif groups:
        bag.write_many(topics.CREEP_FORCES.name, estimates.t_ns.tolist(),
                       estimate_blobs(estimates))


def write_outputs(bag: BagWriter, detections: list) -> None:
    """The detector's adhesion states and events, in publication order."""
    for d, blob in zip(detections, output_blobs(detections), strict=True):
        topic = (topics.ADHESION_EVENTS if isinstance(d, AdhesionEvent)
                 else topics.ADHESION_STATE).name
        bag.write(topic, seconds_to_ns(d.stamp_s), blob)


def output_blobs(detections: list) -> list[bytes]:
    """CDR of each adhesion state and event, in order: encoded from the message's layout, not
    by rclpy, whose CDR leaves the alignment padding unset (two identical runs give
    byte-identical bags); one layout and one batch per message type and frame id (building a
    layout costs ≈ 0.5 ms, a few hundred times a part's encoding of one message)."""
    blobs = [b""] * len(detections)
    groups: dict[tuple, list[int]] = {}
    for i, d in enumerate(detections):
        groups.setdefault((isinstance(d, AdhesionEvent), d.frame_id), []).append(i)
    for (event, _frame), rows in groups.items():
        items = [detections[i] for i in rows]
        template = (rm.adhesion_event_message if event else rm.adhesion_state_message)(items[0])
        columns = cdr.stamp_columns([seconds_to_ns(d.stamp_s) for d in items])
        for f in dataclasses.fields(items[0]):
            if f.name not in ("stamp_s", "frame_id"):
                columns[f.name] = np.array([getattr(d, f.name) for d in items])
        encoded = cdr.encode_rows(template, columns, len(items)).tobytes()
        size = len(encoded) // len(items)
        for k, i in enumerate(rows):
            blobs[i] = encoded[k * size:(k + 1) * size]
    return blobs


def write_track_estimate(bag: BagWriter, run: SimulationRun) -> int:
    """/track/estimate: the curvature and cant the estimator used, one message a grid cell at
    the first stamp the odometry reached it (only when they are not the database as stored,
    which /train/position already carries); the message count."""
    t_ns, blobs = track_estimate_blobs(run)
    if not t_ns:
        return 0
    bag.add_topic(topics.TRACK_ESTIMATE)
    bag.write_many(topics.TRACK_ESTIMATE.name, t_ns, blobs)
    return len(t_ns)


def track_estimate_blobs(run: SimulationRun) -> tuple[list[int], list[bytes]]:
    """The stamps [ns] and CDR of the /track/estimate messages of :func:`write_track_estimate`
    (none with the database as stored), in stamp order."""
    if run.track_source == "database":
        return [], []
    track, profile, match = track_in_use(run)
    reached = np.maximum.accumulate(np.asarray(run.readings["odometry_chainage"], float))
    first = np.searchsorted(reached, profile.grid_m, side="left")
    cells = np.flatnonzero(first < reached.size)
    if cells.size == 0:
        return [], []
    t_ns = np.asarray(sample_stamps_ns(run), dtype=np.int64)[first[cells]]
    x = profile.grid_m[cells]
    nan = np.full(cells.size, np.nan)
    columns = {
        **cdr.stamp_columns(t_ns.tolist()), "chainage_m": x,
        "curvature_per_m": np.asarray(track.curvature(x), float),
        "cant_rad": np.asarray(track.cant_rad(x), float),
        "onboard_curvature_per_m": profile.curvature_per_m[cells],
        "onboard_cant_rad": profile.cant_rad[cells],
        "chainage_offset_m": match.offset_m[cells] if match is not None else nan,
        "chainage_offset_variance_m2": (match.offset_variance_m2[cells] if match is not None
                                        else nan)}
    template = rm.track_estimate_message(0, run.track_source)
    return t_ns.tolist(), cdr.split_blobs(cdr.encode_rows(template, columns, cells.size))


#: /estimator/identification's numeric fields and the Identification field each takes
#: (io/messages.py ``identification_message``)
_IDENTIFICATION_FIELDS = (
    ("lateral_stiffness_scale", "lateral_scale"),
    ("lateral_stiffness_scale_std", "lateral_scale_std"),
    ("yaw_stiffness_scale", "yaw_scale"),
    ("yaw_stiffness_scale_std", "yaw_scale_std"),
    ("stiffness_to_mass_per_s2", "ratio_per_s2"),
    ("stiffness_to_mass_std_per_s2", "ratio_std_per_s2"),
    ("offset_mps2", "offset_mps2"),
    ("offset_std_mps2", "offset_std_mps2"),
)


def write_identification(bag: BagWriter, snapshots) -> int:
    """/estimator/identification: one message per (stamp [s], identification, in use)
    snapshot (estimation/identification.py); the message count. The messages are encoded in
    one batch from columns of the snapshots (one layout: the frame id, the only string, is the
    same in every message; the first message is the template, the others are not built)."""
    if not snapshots:
        return 0
    bag.add_topic(topics.IDENTIFICATION)
    t_ns = [seconds_to_ns(t_s) for t_s, _, _ in snapshots]
    idents = [ident for _, ident, _ in snapshots]
    layout = cdr.CdrLayout(rm.identification_message(t_ns[0], idents[0], snapshots[0][2]))
    sec_ns = [divmod(int(t), 1_000_000_000) for t in t_ns]  # as messages.stamp
    columns = {"header.stamp.sec": np.array([s for s, _ in sec_ns]),
               "header.stamp.nanosec": np.array([n for _, n in sec_ns]),
               "blocks": np.array([int(i.blocks) for i in idents]),
               "usable": np.array([bool(i.usable) for i in idents]),
               "in_use": np.array([bool(in_use) for _, _, in_use in snapshots])}
    for path, name in _IDENTIFICATION_FIELDS:
        columns[path] = np.array([float(getattr(i, name)) for i in idents])
    bag.write_many(topics.IDENTIFICATION.name, t_ns,
                   cdr.split_blobs(layout.encode(columns, len(snapshots))))
    return len(snapshots)


class PartRecorder:
    """The streamed engine's recording of a run's parts into an open bag: the CDR layouts of
    the simulation topics and of the creep-force estimates are built at the first part and
    reused (a layout costs ≈ 0.5 ms, several per part), and each part's columns are encoded
    straight into the chunks' record rows (:class:`~rail_adhesion.io.mcap_writer.RecordRows`:
    one copy of the numbers, no per-topic arrays copied again into records). The messages
    are the bytes :func:`simulation_rows` and :func:`write_estimates` encode (their templates
    hold the run's constants only), in the same order."""

    def __init__(self, bag: BagWriter) -> None:
        self.bag = bag
        self._layouts: dict[tuple, tuple] = {}

    def simulation(self, part: SimulationRun, t_ns: list[int]) -> None:
        """Every sample's simulation topics, per sample in the recorder's topic order."""
        self.write_encoded(self.encode_simulation(part, t_ns), t_ns)

    def encode_simulation(self, part: SimulationRun, t_ns: list[int]):
        """:meth:`simulation`'s records, encoded (for :meth:`write_encoded`; any thread,
        once the bag's topics are registered)."""
        extra = topics.LONGITUDINAL_TOPICS if "axle_tacho" in part.readings else ()
        names = [topics.WHEELSET_IMU.name, topics.BOGIE_IMU.name, topics.SUSPENSION.name,
                 topics.POSITION.name, topics.FIX.name, *(t.name for t in extra),
                 topics.GROUND_TRUTH.name]
        if not t_ns:
            return None
        specs = simulation_columns(part, t_ns, 0, len(t_ns))
        return self._encode(("simulation", *names), names, [specs[name] for name in names],
                            len(t_ns))

    def write_encoded(self, encoded, t_ns: Sequence[int]) -> None:
        """Records of :meth:`encode_simulation` or :meth:`_encode` (None: no samples)."""
        if encoded is not None:
            layout, names, rows = encoded
            self.bag.write_record_rows(layout, names, t_ns, rows)

    def estimates(self, record: EstimateRecord) -> None:
        """The part's creep-force estimates (one sensor name: cached layout; else as
        :func:`write_estimates`)."""
        if len(record) == 0:
            return
        sensors = list(dict.fromkeys(record.sensor))
        if len(sensors) != 1:
            write_estimates(self.bag, record)
            return
        key = ("estimate", sensors[0], record.longitudinal is None)
        template = partial(_estimate_template, record)
        self._write(key, [topics.CREEP_FORCES.name], [(template, estimate_columns(record))],
                    record.t_ns)

    def _write(self, key: tuple, names: list[str], specs: list[tuple[Callable, dict]],
               t_ns: Sequence[int]) -> None:
        self.write_encoded(self._encode(key, names, specs, len(t_ns)), t_ns)

    def _encode(self, key: tuple, names: list[str], specs: list[tuple[Callable, dict]],
                n: int) -> tuple:
        """(layout, topic names, rows) of ``n`` samples' records, their payloads encoded
        from ``specs``' columns (the layout of ``key`` built at its first use)."""
        found = self._layouts.get(key)
        if found is None:
            payloads, paths = [], []
            for make, _ in specs:
                layout = cdr.CdrLayout(make())
                payloads.append((layout.dtype, layout.encode({}, 1).tobytes()))
                paths.append(layout.paths)
            found = self._layouts[key] = (self.bag.record_rows(names, payloads), paths)
        layout, paths = found
        rows = layout.rows(n)
        for j, (_, columns) in enumerate(specs):
            unknown = set(columns) - paths[j]
            if unknown:
                raise KeyError(f"no such field(s): {', '.join(sorted(unknown))}")
            for path, values in columns.items():
                rows[f"{j}:{path}"] = np.asarray(values)
        return layout, names, rows


def _estimate_template(record: EstimateRecord):
    """The record's first estimate as a message (its sensor name and, without a
    longitudinal channel, those fields' NaN are what the columns do not set)."""
    return rm.estimate_message(record.estimate_at(0), int(record.t_ns[0]))


def record_simulation(out_dir: str | Path, run: SimulationRun) -> Path:
    with BagWriter(out_dir, bulk=True) as bag:
        write_simulation(bag, run)
    return Path(out_dir)


def record_pipeline(out_dir: str | Path, result: PipelineRun) -> Path:
    """The offline engine's bag: the topics the ROS engine's recorder writes."""
    with BagWriter(out_dir, bulk=True) as bag:
        write_run_info(bag, result.simulation.scenario)
        write_simulation(bag, result.simulation)
        write_track_estimate(bag, result.simulation)
        write_identification(bag, result.estimates.identification)
        write_detections(bag, result.estimates, result.detections)
    return Path(out_dir)
