"""Checks of the verbs' options at the boundary, before any work starts (docs/reliability.md).

Every number given on the command line is finite and in its range, every topic is one the
project knows, an address answers, a scenario fits in the stated resource limits; a failed
check is an :class:`~rail_adhesion.cli.common.InputError` naming the option (exit 2).
"""

from __future__ import annotations

import math
import socket
import sys
from urllib.parse import urlsplit

from rail_adhesion.cli.common import InputError, track_source
from rail_adhesion.config import clip
from rail_adhesion.estimation.faults import load_fault_config
from rail_adhesion.io import topics as t

MAX_REPLAY_RATE = 1000.0  # recorded timing × rate: beyond this, "as fast as possible" (0) is meant
MAX_SAMPLES = 20_000_000  # time stamps of one run: ≈ 11 h at 500 Hz, ≈ 6 GB of columns
BYTES_PER_SAMPLE = 320  # the offline engine's columns per stamp (truth, sensors, estimate)
MAX_RUN_BYTES = 8 * 1024**3
MIN_STAMPS = 20  # a route shorter than this many samples gives no estimate at all


def finite_option(name: str, value: float, *, ge: float | None = None,
                  le: float | None = None) -> float:
    """``value`` of option ``name``: finite and within [ge, le]."""
    if not math.isfinite(value):
        raise InputError(f"{name}: must be a finite number (got {value})")
    if ge is not None and value < ge:
        raise InputError(f"{name}: must be >= {ge:g} (got {value:g})")
    if le is not None and value > le:
        raise InputError(f"{name}: must be <= {le:g} (got {value:g})")
    return value


def check_replay_options(args, reader) -> None:
    """``replay``: rate, start offset and topics against the bag (``reader``)."""
    finite_option("--rate", args.rate, ge=0.0, le=MAX_REPLAY_RATE)
    finite_option("--start-offset-s", args.start_offset_s, ge=0.0)
    if reader.start_ns is not None and args.start_offset_s * 1e9 >= reader.end_ns - reader.start_ns:
        raise InputError(f"--start-offset-s: {args.start_offset_s:g} s is beyond the bag's end "
                         f"({(reader.end_ns - reader.start_ns) * 1e-9:.3f} s long)")
    if args.topics is not None:
        sensors, longitudinal = check_replay_topics(args.topics, reader)
        check_onboard_track_topics(args)  # refused before any note
        if sensors:
            print(f"rail-adhesion replay: note: without {', '.join(sensors)}: the estimator "
                  "goes on with the other sensors (reported silent on /diagnostics)",
                  file=sys.stderr)
        if longitudinal:
            print(f"rail-adhesion replay: note: without {', '.join(longitudinal)}: no "
                  "longitudinal estimate (the lateral channel goes on alone)", file=sys.stderr)
    for name in (args.topics or [x.name for x in t.SENSOR_TOPICS]):
        known = t.BY_NAME.get(name)
        stored = reader.topics.get(name)
        if known is not None and stored is not None and stored != known.type_name:
            raise InputError(f"{reader.path}: topic {name} has type {clip(stored, 80)}, "
                             f"expected {known.type_name}")


#: what the estimator needs of a replay: the odometry (chainage and speed, the track look-up
#: of every stamp) and at least one measurement topic; the others may be left out
ESTIMATOR_NEEDS = (t.POSITION.name, (t.WHEELSET_IMU.name, t.BOGIE_IMU.name, t.SUSPENSION.name))


def check_onboard_track_topics(args) -> None:
    """A replay on the on-board track (``--no-track-database``, ``--track-source matched`` or
    ``on_board``) builds it from the odometry and the suspended-mass IMU: both must be among
    ``--topics``, on either engine (the ROS nodes would otherwise build it from topics the
    user left out)."""
    source = track_source(args)
    needed = (t.POSITION.name, t.BOGIE_IMU.name)
    if source in (None, "database") or all(x in args.topics for x in needed):
        return
    option = "--no-track-database" if getattr(args, "no_track_database", False) else \
        f"--track-source {source}"
    raise InputError(f"{option}: the on-board track needs {' and '.join(needed)} among "
                     f"--topics; given {', '.join(args.topics)}")


def check_replay_topics(names: list[str], reader) -> tuple[list[str], list[str]]:
    """Every topic known and in the bag, and a set the estimator can run on
    (:data:`ESTIMATOR_NEEDS`: with less it would never produce an estimate, and the replay
    would end with none); returns the sensor topics left out (the estimator goes on
    without them, reporting them silent) and the longitudinal ones the bag has but ``names``
    leaves out (no longitudinal estimate without them)."""
    known = {x.name for x in t.REPLAYED_TOPICS}
    for name in names:
        if name not in known:
            raise InputError(f"--topics: {clip(name, 80)} is not a replayable topic (one of "
                             f"{', '.join(sorted(known))})")
        if name not in reader.topics:
            raise InputError(f"--topics: {name} is not in the bag {reader.path}")
    odometry, measurements = ESTIMATOR_NEEDS
    if odometry not in names or not any(m in names for m in measurements):
        raise InputError(f"--topics: the estimator needs {odometry} and at least one of "
                         f"{', '.join(measurements)}; given {', '.join(names)}")
    sensors = [x.name for x in t.SENSOR_TOPICS if x.name not in names]
    longitudinal = [x.name for x in t.LONGITUDINAL_TOPICS
                    if x.name not in names and x.name in reader.topics]
    return sensors, longitudinal


def check_scheduler(address: str | None, timeout_s: float = 5.0) -> None:
    """A ``tcp://HOST:PORT`` scheduler answers a connection before any run is submitted."""
    if address is None:
        return
    parts = urlsplit(address)
    if parts.scheme != "tcp":
        return
    try:
        port = parts.port
        host = parts.hostname
    except ValueError:
        port, host = None, None
    if not host or port is None:
        raise InputError(f"--scheduler {clip(address, 80)}: expected tcp://HOST:PORT")
    try:
        with socket.create_connection((host, port), timeout=timeout_s):
            pass
    except OSError as exc:
        raise InputError(f"--scheduler {clip(address, 80)}: cannot connect "
                         f"({exc.strerror or type(exc).__name__})") from None


def run_time_s(scenario) -> tuple[float, float]:
    """(sensor time of the run, the part of it standing at stops) [s]: the route at constant
    speed, or the ideal driver's time over the speed profile — ∫ds/v between the points (v²
    linear in s: 2L/(v₀ + v₁) per segment) plus each stop's dwell (docs/physics.md §5.4);
    a stop at the route's end adds no dwell."""
    if not scenario.varying_speed:
        return scenario.track.length_m / scenario.speed_mps, 0.0
    profile, length_m = scenario.speed_profile, scenario.track.length_m
    dwell_s = sum(p.dwell_s for p in profile.points
                  if p.speed_mps == 0.0 and p.chainage_m < length_m)
    return profile.duration_s(length_m), dwell_s


def _run_text(scenario, seconds: float, dwell_s: float) -> str:
    """How the run's time comes about, for a refusal."""
    rate = f"{scenario.sensors.rate_hz:g} Hz"
    if not scenario.varying_speed:
        return f"{scenario.track.length_m:g} m at {scenario.speed_mps:g} m/s, {rate}"
    return (f"{seconds:.6g} s over the {scenario.track.length_m:g} m speed profile, "
            f"{dwell_s:.6g} s of it at stops, {rate}")


def check_run_size(scenario) -> None:
    """Refuse a run whose sample count or memory would exceed the stated limits, or whose
    route is too short or speed out of range for the estimator to give anything. The sample
    count is the run's sensor time (:func:`run_time_s`: the speed profile and its stops
    included) times the sensor rate."""
    seconds, dwell_s = run_time_s(scenario)
    samples = seconds * scenario.sensors.rate_hz
    if samples > MAX_SAMPLES or samples * BYTES_PER_SAMPLE > MAX_RUN_BYTES:
        how = _run_text(scenario, seconds, dwell_s)
        raise InputError(
            f"scenario {scenario.name}: {samples:.3g} samples ({how}) exceed the limit of "
            f"{MAX_SAMPLES:.3g} samples / {MAX_RUN_BYTES / 1024**3:.0f} GB of one run; split "
            "the route")
    if samples < MIN_STAMPS:
        raise InputError(
            f"scenario {scenario.name}: only {samples:.3g} samples "
            f"({_run_text(scenario, seconds, dwell_s)}); at least {MIN_STAMPS} are needed")
    # the fault guard drops every position outside its speed range, and without positions
    # the estimator gives nothing: such a run would end "successfully" with no estimate
    low, high = load_fault_config().ranges.get("speed_mps", (0.0, math.inf))
    if not low <= scenario.speed_mps <= high:
        raise InputError(
            f"scenario {scenario.name}: speed_mps: {scenario.speed_mps:g} m/s is outside the "
            f"range [{low:g}, {high:g}] m/s the estimator accepts (config/faults.yaml "
            "fault_detection.ranges.speed_mps); it would give no estimate")
