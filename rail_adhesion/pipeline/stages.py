"""Message-level stages shared by the offline engine and the ROS nodes (no ROS imports).

A stage receives the contents of one message at a time — what a node's subscription callback
gets — and calls the core. The ROS estimator node and the offline engine feed the same stage
in the same order, so they produce the same numbers.

Order within one time stamp (also the reorder buffer's tie-break): position first (it carries
the chainage and speed the track database is read at), then the wheelset IMU, the suspended-mass
IMU and the suspension deflection; in runs with a speed profile the tachometer, the reference
speed and the demand follow (they go to the longitudinal channel, physics.md §4.6, whose output
the stamp's estimate carries).
"""

from __future__ import annotations

import dataclasses
import heapq
import itertools
import math
from collections.abc import Iterator
from typing import NamedTuple

import numpy as np

from rail_adhesion.detection.detector import Detector
from rail_adhesion.estimation.estimator import (
    CreepForceEstimate,
    CreepForceEstimator,
    EstimatorConfig,
)
from rail_adhesion.estimation.faults import (
    BOGIE_IMU,
    CLEAN,
    DEFLECTION,
    POSITION,
    TOPIC_NAMES,
    WHEELSET_IMU,
    WHOLE_CLEAN,
    FaultConfig,
    SensorGuard,
)
from rail_adhesion.estimation.identification import (
    IdentificationConfig,
    OnlineIdentification,
    load_identification_config,
)
from rail_adhesion.estimation.load_weigh import plausible_load, vehicle_with_load
from rail_adhesion.estimation.longitudinal import (
    NAN_OUTPUT,
    LongitudinalChannel,
    LongitudinalOutput,
)
from rail_adhesion.estimation.model import SENSOR_BLOCKS
from rail_adhesion.estimation.positioning import TrainPosition
from rail_adhesion.estimation.start_up import StartUpConfig, StartUpValidity, load_start_up_config
from rail_adhesion.pipeline.positioning import HeldOutputs

_READING_KINDS = (WHEELSET_IMU, BOGIE_IMU, DEFLECTION)
#: the longitudinal sensor kinds (after the four of faults.TOPIC_NAMES): a = ω [rad/s], b = its
#: variance; a = reference speed [m/s], b = its variance; a = demand [N], b = WSP active (1/0)
TACHO, REFERENCE_SPEED, DEMAND = 4, 5, 6
LONGITUDINAL_KINDS = (TACHO, REFERENCE_SPEED, DEMAND)
#: the smallest reference-speed variance the longitudinal filter takes (noise-free sensors)
MIN_SPEED_VARIANCE = 1e-6


class SensorMessage(NamedTuple):
    """The contents of one sensor message: its kind, stamp and readings (SI units)."""

    kind: int
    t_ns: int
    a: float  # position: chainage [m]; IMU: yaw rate [rad/s]; deflection: lateral [m]
    b: float  # position: speed [m/s]; IMU: lateral specific force [m/s²]; deflection: yaw [rad]
    # (the longitudinal kinds: LONGITUDINAL_KINDS)


class EstimatorStage:
    """Feeds sensor messages to the :class:`CreepForceEstimator` (§7), behind a
    :class:`~rail_adhesion.estimation.faults.SensorGuard`.

    The filter starts at the first position message (it needs chainage and speed to look the
    track up). Returns an estimate after every applied IMU or deflection message, None for
    position messages and for messages that could not be applied (counted).

    The guard drops faulty readings (non-finite, out of range, duplicate or out-of-order
    stamps, stuck sensors) and restarts the filter on a time jump (``restarts``); while the
    odometry is in a gap the chainage is dead-reckoned from the last speed. An estimate with a
    non-finite force, covariance or state is never returned (``nonfinite_outputs``); creepages,
    undefined below the filter's ``min_speed_mps``, come out as 0 there (no excitation). A clean
    stream goes through unchanged.
    """

    def __init__(self, vehicle, track, config: EstimatorConfig | None = None,
                 rate_hz: float | None = None, faults: FaultConfig | None = None,
                 identification: IdentificationConfig | None = None,
                 start_up: StartUpConfig | None = None) -> None:
        rates = None
        if rate_hz is not None:

            rates = {name: float(rate_hz) for name in SENSOR_BLOCKS if name != "lateral_pseudo"}
        self._build = (vehicle, config, track, rates)
        self._prepared_mps: float | None = None
        self.axle_load_n: float | None = None  # the load-weigh reading in use (None: nominal)
        self.estimator = CreepForceEstimator(vehicle, config, track, sensor_rates_hz=rates)
        self._identification_config = (identification if identification is not None
                                       else load_identification_config())
        self.identification = self._identifier(vehicle, 0.0)
        self._pair: list = [None, None, None]  # the stamp, z3 and z4 the identifier waits for
        #: which estimates may be judged (§7.13)
        self.validity = StartUpValidity(
            start_up if start_up is not None else load_start_up_config(),
            bool(self.estimator.calibration.sensors))
        self.guard = SensorGuard(faults)
        self._rate_hz = rate_hz
        self.longitudinal: LongitudinalChannel | None = None  # built at the first reading
        self._lon: tuple[int, LongitudinalOutput] | None = None  # the latest (stamp, output)
        self.longitudinal_received = 0
        self.enabled = set(self.estimator.sensors)
        # every reading of the four messages is an enabled block (_feed_whole applies)
        self._whole = self.enabled >= {"wheelset_gyro", "wheelset_accelerometer",
                                       "bogie_accelerometer", "suspension_lateral_deflection",
                                       "suspension_yaw_deflection"}
        self.chainage_m = math.nan
        self.speed_mps = math.nan
        self._position_ns = 0
        self.received = dict.fromkeys(TOPIC_NAMES, 0)
        self.applied = dict.fromkeys(TOPIC_NAMES, 0)
        self.rejected = dict.fromkeys(TOPIC_NAMES, 0)
        self.restarts = 0
        self.nonfinite_outputs = 0
        self.errors = 0  # filter exceptions on a reading (the reading is dropped, counted)
        self.last_error = ""

    def prepare(self, speed_mps: float) -> None:
        """Compute ahead what the first sample would (the discretisation at the sensor rate,
        the response bank's models at ``speed_mps``): caches only, no filter state changes —
        so that a live stream's first samples are not late."""
        self._prepared_mps = speed_mps
        self.estimator.prepare(speed_mps)

    def _identifier(self, vehicle, mass_relative_std: float) -> OnlineIdentification | None:
        """The on-line identification beside the estimator (§7.12), None when disabled."""
        cfg = self._identification_config
        if not cfg.enabled or not {"bogie_accelerometer", "suspension_lateral_deflection"} \
                <= set(self.estimator.sensors):
            return None
        return OnlineIdentification(vehicle, self._build[0], cfg, mass_relative_std)

    def _estimator_on(self, vehicle) -> CreepForceEstimator:
        """A new estimator of the stage's settings on ``vehicle``."""
        _, config, track, rates = self._build
        return CreepForceEstimator(vehicle, config, track, sensor_rates_hz=rates)

    def switch_model(self) -> None:
        """The estimator changes to the identified stiffness, going on from its state."""
        self.estimator = self.identification.switch(self.estimator, self._estimator_on)

    def _identify(self, messages, speed_mps: float, t_ns: int) -> None:
        """The stamp's z3 and z4 to the identifier once both have been applied (in one call or
        message by message); the model change when it is due."""
        ident = self.identification
        if ident is None:
            return
        if self._pair[0] != t_ns:
            self._pair = [t_ns, None, None]
        pair = self._pair
        for readings in messages:
            pair[1] = readings.get("bogie_accelerometer", pair[1])
            pair[2] = readings.get("suspension_lateral_deflection", pair[2])
        _, z3, z4 = pair
        if z3 is None or z4 is None:
            return
        self._identify_pair(t_ns, z3, z4, speed_mps)

    def _identify_pair(self, t_ns: int, z3: float, z4: float, speed_mps: float) -> None:
        """A stamp's z3 and z4, both applied, to the identifier (:meth:`_identify`)."""
        ident = self.identification
        if ident is None:
            return
        if self._pair[0] is not None:
            self._pair = [None, None, None]
        inputs = self.estimator._inputs
        kappa = inputs.curvature_per_m if inputs is not None else math.inf
        if ident.add(t_ns * 1e-9, z3, z4, speed_mps, kappa):
            self.switch_model()

    def set_axle_load(self, load_n: float, variance_n2: float | None = None) -> bool:
        """A load-weigh reading (/vehicle/axle_load, §7.10). Before the filter's first reading
        the estimator is rebuilt on the measured load; later readings are not used (the load
        changes only at stops, and a model change mid-run would be a step in the forces).
        ``variance_n2``: the reading's, which the identified stiffness's 1σ includes (§7.12).
        Returns whether the model uses this reading."""
        vehicle, config, track, rates = self._build
        if not plausible_load(float(vehicle.axle_load_n), float(load_n)):
            return False
        if self.axle_load_n == load_n:
            return True
        if any(self.applied.values()):
            return False
        self.axle_load_n = float(load_n)
        in_use = vehicle_with_load(vehicle, load_n)
        self.estimator = CreepForceEstimator(in_use, config, track, sensor_rates_hz=rates)
        mass_std = 0.0
        if variance_n2 is not None and math.isfinite(variance_n2) and variance_n2 > 0:
            mass_std = math.sqrt(variance_n2) / float(in_use.gravity_mps2) / float(
                in_use.suspended_mass_kg)
        self.identification = self._identifier(in_use, mass_std)
        if self._prepared_mps is not None:
            self.estimator.prepare(self._prepared_mps)
        return True

    def _readings(self, message: SensorMessage, valid=(True, True)) -> dict[str, float]:
        if message.kind == WHEELSET_IMU:
            names = ("wheelset_gyro", "wheelset_accelerometer")
            values = (message.a, message.b)
        elif message.kind == BOGIE_IMU:
            names, values, valid = ("bogie_accelerometer",), (message.b,), valid[1:]
        else:
            names = ("suspension_lateral_deflection", "suspension_yaw_deflection")
            values = (message.a, message.b)
        return {n: v for n, v, ok in zip(names, values, valid, strict=True)
                if ok and n in self.enabled}

    def reset(self) -> None:
        """Restart the stream: filter back to its initial state, position unknown."""
        self.estimator.reset()
        self.validity.restart()
        self.chainage_m = math.nan
        self.speed_mps = math.nan
        self.restarts += 1

    def feed(self, message: SensorMessage) -> CreepForceEstimate | None:
        """One message; the estimate after it (see :meth:`feed_group`)."""
        return self.feed_group((message,))

    def feed_group(self, messages) -> CreepForceEstimate | None:
        """All messages of one time stamp, in order; the estimate after the last of them.

        The guard checks each message; the readings it lets through go to the filter
        together (:meth:`CreepForceEstimator.process_stamp`: the numbers of applying them
        message by message, one output, one call of the filter's step). A restart, a
        position message or a change of the chainage they are taken at applies what was
        collected before it first. A whole stamp — the four topics in canonical order, each
        message passed as it is — takes a shorter way to the same call (:meth:`_feed_whole`).
        The longitudinal messages go to the longitudinal channel first; the estimate of the
        same stamp carries its output."""
        if messages and messages[-1].kind >= TACHO:
            t_ns = messages[-1].t_ns
            messages = self._take_longitudinal(messages)
            estimate = self._feed_lateral(messages) if messages else None
            lon = self._lon
            if estimate is not None and lon is not None and lon[0] == t_ns:
                estimate = dataclasses.replace(estimate, longitudinal=lon[1])
            return estimate
        return self._feed_lateral(messages)

    def _take_longitudinal(self, messages) -> list:
        """The longitudinal messages of one stamp (the tail of a canonical group) into the
        channel; the other messages."""
        rest, lon = [], {}
        for m in messages:
            if m.kind >= TACHO:
                lon[m.kind] = m
            else:
                rest.append(m)
        self.longitudinal_received += len(lon)
        tacho, ref, demand = (lon.get(k) for k in LONGITUDINAL_KINDS)
        t_ns = next(iter(lon.values())).t_ns
        force, wsp = (math.nan, False) if demand is None else (demand.a, demand.b != 0.0)
        if tacho is None or ref is None:
            out = NAN_OUTPUT._replace(demand_force_n=force, wsp_active=wsp)
        else:
            out = self.longitudinal_channel(ref.b).update(t_ns, ref.a, tacho.a, force, wsp)
        self._lon = (t_ns, out)
        return rest

    def longitudinal_channel(self, speed_variance: float) -> LongitudinalChannel:
        """The longitudinal channel, built on the first reference-speed reading's variance."""
        if self.longitudinal is None:
            rate = self._rate_hz or self.estimator.config.sensors["wheelset_gyro"].rate_hz
            var = speed_variance if speed_variance > MIN_SPEED_VARIANCE else MIN_SPEED_VARIANCE
            vehicle = vehicle_with_load(self._build[0], self.axle_load_n)  # the measured mass
            self.longitudinal = LongitudinalChannel(vehicle, var, 1.0 / float(rate))
        return self.longitudinal

    def _feed_lateral(self, messages) -> CreepForceEstimate | None:
        """:meth:`feed_group` of the four lateral topics."""
        if len(messages) == 4 and self._whole:
            position, wheelset, bogie, deflection = messages
            t_ns = position.t_ns
            if (position.kind == POSITION and wheelset.kind == WHEELSET_IMU
                    and bogie.kind == BOGIE_IMU and deflection.kind == DEFLECTION
                    and wheelset.t_ns == t_ns and bogie.t_ns == t_ns
                    and deflection.t_ns == t_ns):
                return self._feed_whole(t_ns, [(m.a, m.b) for m in messages], messages)
        return self._feed(messages)

    def feed_stamp(self, t_ns: int, readings) -> CreepForceEstimate | None:
        """:meth:`feed_group` of one stamp's four messages in canonical order (POSITION …
        DEFLECTION), given as their (a, b) readings (tuples)."""
        if self._whole:
            return self._feed_whole(t_ns, readings)
        return self._feed([SensorMessage(kind, t_ns, a, b)
                           for kind, (a, b) in enumerate(readings)])

    def _feed_whole(self, t_ns: int, readings, messages=None) -> CreepForceEstimate | None:
        """A whole stamp (:meth:`feed_group`; ``messages`` its messages if at hand): what
        :meth:`_feed` does with it when the guard passes every message as it is and the
        position is known — the position taken, the three reading messages applied together
        (:meth:`CreepForceEstimator.process_whole_stamp`) — else :meth:`_feed` on the guard's
        verdicts. A stamp the whole-stamp test declines is checked message by message; if
        each message passes as it is, it takes the same way (what :meth:`_feed` would do with
        it: no dead reckoning, the position being the stamp's)."""
        verdicts = self.guard.check_whole(t_ns, readings)
        if verdicts is None:  # declined (e.g. a scan for silent topics is due): each message
            check = self.guard.check
            verdicts = [check(kind, t_ns, a, b) for kind, (a, b) in enumerate(readings)]
            if all(v is CLEAN for v in verdicts):  # each passed as it is: as the common case
                verdicts = WHOLE_CLEAN
        (chainage_m, speed_mps), (gyro, accel), (_, bogie), (lateral, yaw) = readings
        if verdicts is not WHOLE_CLEAN or math.isnan(chainage_m):
            if messages is None:
                messages = [SensorMessage(kind, t_ns, a, b)
                            for kind, (a, b) in enumerate(readings)]
            return self._feed(messages, verdicts)
        received = self.received
        for kind in TOPIC_NAMES:
            received[kind] += 1
        self.chainage_m, self.speed_mps = chainage_m, speed_mps
        self._position_ns = t_ns
        self.applied[POSITION] += 1
        try:
            estimate = self.estimator.process_whole_stamp((gyro, accel, bogie, lateral, yaw),
                                                          t_ns * 1e-9, chainage_m, speed_mps)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
            return self._failed(exc)
        return self._applied(_READING_KINDS, estimate, speed_mps, t_ns, pair=(bogie, lateral))

    def _feed(self, messages, verdicts=()) -> CreepForceEstimate | None:
        """:meth:`feed_group` message by message; ``verdicts``: the guard's verdicts on the
        first messages, already asked for."""
        estimate = None
        stamp: list[tuple[int, dict[str, float]]] = []  # (kind, readings) to apply together
        at = (math.nan, math.nan, 0)  # the chainage, speed and stamp they are taken at
        check = self.guard.check
        for i, message in enumerate(messages):
            kind = message.kind
            self.received[kind] += 1
            verdict = (verdicts[i] if i < len(verdicts)
                       else check(kind, message.t_ns, message.a, message.b))
            if verdict.restart:
                estimate = self._apply(stamp, *at) or estimate
                self.reset()
            if not verdict.accept:
                self.rejected[kind] += 1
                continue
            if kind == POSITION:
                estimate = self._apply(stamp, *at) or estimate
                self.chainage_m, self.speed_mps = message.a, message.b
                self._position_ns = message.t_ns
                self.applied[POSITION] += 1
                continue
            if math.isnan(self.chainage_m):
                continue  # no position yet: the track inputs are unknown
            readings = self._readings(message, verdict.valid)
            if not readings:
                if verdict.faults:
                    self.rejected[kind] += 1
                continue
            chainage_m = self.chainage_m
            if self.guard.position_stale(message.t_ns) is not None:
                # odometry in a gap: dead-reckon from the last speed (clean streams never get
                # here)
                chainage_m += self.speed_mps * (message.t_ns - self._position_ns) * 1e-9
            where = (chainage_m, self.speed_mps, message.t_ns)
            if stamp and where != at:
                estimate = self._apply(stamp, *at) or estimate
            at = where
            stamp.append((kind, readings))
        return self._apply(stamp, *at) or estimate

    def _apply(self, stamp: list, chainage_m: float, speed_mps: float, t_ns: int
               ) -> CreepForceEstimate | None:
        """Give the collected readings of one stamp to the filter (and empty ``stamp``)."""
        if not stamp:
            return None
        kinds = [kind for kind, _ in stamp]
        messages = [readings for _, readings in stamp]
        stamp.clear()
        return self._apply_readings(kinds, messages, chainage_m, speed_mps, t_ns)

    def _apply_readings(self, kinds, messages, chainage_m: float, speed_mps: float, t_ns: int
                        ) -> CreepForceEstimate | None:
        """:meth:`_apply` of the readings of messages of ``kinds``."""
        try:
            estimate = self.estimator.process_stamp(messages, t_ns * 1e-9, chainage_m,
                                                    speed_mps)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
            return self._failed(exc)
        return self._applied(kinds, estimate, speed_mps, t_ns, messages)

    def _applied(self, kinds, estimate: CreepForceEstimate | None, speed_mps: float,
                 t_ns: int, messages=(), pair=None) -> CreepForceEstimate | None:
        """The filter's estimate after the readings of messages of ``kinds`` (``messages``:
        their readings by name, for the identifier; ``pair``: instead, a whole stamp's z3 and
        z4), screened (:meth:`_finite`); the messages count as applied if it is published."""
        if estimate is None:
            return None
        estimate = self._finite(estimate, self.estimator.published_finite)
        if estimate is not None:
            for kind in kinds:
                self.applied[kind] += 1
            estimate.valid = self.validity.one(estimate.chainage_m, estimate.reset,
                                               estimate.calibrated)
            if pair is None:
                self._identify(messages, speed_mps, t_ns)
            else:
                self._identify_pair(t_ns, pair[0], pair[1], speed_mps)
        return estimate

    def _failed(self, exc: Exception) -> None:
        """A reading the filter could not use: drop the stamp's readings and restart cleanly,
        never crash (counted)."""
        self.errors += 1
        self.last_error = f"{type(exc).__name__}: {exc}"
        self.reset()

    def _finite(self, e: CreepForceEstimate, checked: bool = False
                ) -> CreepForceEstimate | None:
        """The estimate if every published number is finite (creepages: 0 where undefined),
        else None; a non-finite filter state is restarted. ``checked``: the chainage, state,
        variances and covariance are known to be finite (the compiled stamp checks them)."""
        core = (e.chainage_m, e.lateral_force_n, e.yaw_moment_nm)
        if not checked and not (
                all(math.isfinite(v) for v in core) and np.isfinite(e.force_covariance).all()
                and np.isfinite(e.state).all() and np.isfinite(e.state_variance).all()):
            self.nonfinite_outputs += 1
            self.reset()
            return None
        if math.isfinite(e.creepage_lateral) and math.isfinite(e.creepage_longitudinal_left):
            return e
        return dataclasses.replace(
            e, creepage_lateral=e.creepage_lateral if math.isfinite(e.creepage_lateral) else 0.0,
            creepage_longitudinal_left=(e.creepage_longitudinal_left
                                        if math.isfinite(e.creepage_longitudinal_left) else 0.0))


def stamp_groups(messages) -> Iterator[list[SensorMessage]]:
    """Group a time-ordered message stream into lists of equal stamp."""
    group: list[SensorMessage] = []
    for message in messages:
        if group and message.t_ns != group[0].t_ns:
            yield group
            group = []
        group.append(message)
    if group:
        yield group


class ReorderBuffer:
    """Releases messages in (stamp, kind) order: topics arrive independently, the filter must
    see them in time order.

    A stamp is released as soon as every kind in ``complete_kinds`` has arrived for it and all
    older stamps are out (each topic is delivered in order, so nothing older can still come),
    and otherwise once it is older than the newest stamp by ``window_ns`` (a sensor that has
    dropped out delays the others by at most the window).

    The usual stream — one stamp at a time, its messages in any order — is held in a plain
    list until complete; a message of another stamp before that moves it to the heap.

    A kind whose producer reports what it has sent (:meth:`confirm`, from the producer's stream
    status in a pipeline) is waited for instead: its stamps are final up to its newest message
    or up to where the producer's count says nothing more of it is on its way. A topic held
    up in transport (a reliable writer repairing a lost sample holds back that topic's later
    ones, ≈ 1 s) then delays the others rather than being overtaken by the window, which
    would lose its late messages and every estimate of that second.
    """

    def __init__(self, window_ns: int, complete_kinds=None) -> None:
        self.window_ns = int(window_ns)
        self.complete_kinds = frozenset(complete_kinds) if complete_kinds else None
        self._heap: list[tuple[int, int, int, SensorMessage]] = []
        self._kinds: dict[int, set[int]] = {}
        self._counter = itertools.count()
        self._current: list[SensorMessage] = []  # the one stamp held, while the heap is empty
        self._fast = self.complete_kinds is not None and self.window_ns > 0
        self._newest = -(2**63)
        self.released_until = -(2**63)
        self.late = 0
        self._newest_of: dict[int, int] = {}  # kind → its newest stamp pushed
        # kind → stamp up to which its producer has nothing more on its way (None: unknown yet,
        # but the producer reports: the kind is waited for, not released by the window)
        self._confirmed: dict[int, int | None] = {}

    def push(self, message: SensorMessage) -> list[SensorMessage]:
        """Add a message; the messages that are now due, in order."""
        t_ns = message.t_ns
        if t_ns < self.released_until:
            self.late += 1  # older than what was already released: would go back in time
            return []
        self._newest_of[message.kind] = t_ns  # each kind arrives in stamp order
        if self._fast and not self._heap:
            current = self._current
            if not current or current[0].t_ns == t_ns:
                current.append(message)
                if t_ns > self._newest:
                    self._newest = t_ns
                if (len(current) >= len(self.complete_kinds)
                        and {m.kind for m in current} >= self.complete_kinds):
                    # complete, nothing older held: released (the window releases nothing,
                    # the stamp being the newest)
                    self._current = []
                    self.released_until = t_ns
                    return sorted(current, key=_kind)  # stable: arrival order within a kind
                return []
            self._spill()
        self._hold(message)
        self._newest = max(self._newest, t_ns)
        out = []
        if self.complete_kinds is not None:
            while self._heap and self._kinds[self._heap[0][0]] >= self.complete_kinds:
                out += self._release(self._heap[0][0])
        out += self._release(self._final_ns())
        return out

    def confirm(self, confirmed: dict[int, int | None]) -> list[SensorMessage]:
        """The producers' word per kind: the stamp up to which nothing more of it is on its
        way (every message they announced has arrived), or None (some is still on its way).
        A kind named here is no longer released by the window; the messages now due."""
        self._confirmed.update(confirmed)
        self._spill()
        return self._release(self._final_ns())

    def release_by_window(self) -> list[SensorMessage]:
        """What the window alone would release (the producer's word is overdue: the held-up
        topic is given up, its messages will count as late)."""
        self._spill()
        return self._release(self._newest - self.window_ns)

    def _final_ns(self) -> int:
        """The newest stamp every kind is final up to: nothing older can still arrive."""
        by_window = self._newest - self.window_ns
        if not self._confirmed or self.complete_kinds is None:
            return by_window
        final = []
        for kind in self.complete_kinds:
            if kind not in self._confirmed:
                final.append(by_window)  # no word from its producer: the window
                continue
            confirmed = self._confirmed[kind]
            final.append(max(self._newest_of.get(kind, self.released_until), self.released_until,
                             -(2**63) if confirmed is None else confirmed))
        return min(final)

    def _hold(self, message: SensorMessage) -> None:
        """Into the heap, with its kind noted for its stamp."""
        heapq.heappush(self._heap, (message.t_ns, message.kind, next(self._counter), message))
        self._kinds.setdefault(message.t_ns, set()).add(message.kind)

    def _spill(self) -> None:
        """Move the held stamp to the heap (they arrived before anything in it)."""
        for message in self._current:
            self._hold(message)
        self._current = []

    def flush(self) -> list[SensorMessage]:
        self._spill()
        return self._release(2**63 - 1)

    def restart(self) -> list[SensorMessage]:
        """Release everything held, then accept any stamp again (after a backward time jump,
        e.g. a bag loop: without this every later message would count as late)."""
        out = self.flush()
        self._newest = -(2**63)
        self.released_until = -(2**63)
        self._newest_of.clear()
        self._confirmed = dict.fromkeys(self._confirmed)  # the producers' word is to come again
        return out

    def _release(self, until_ns: int) -> list[SensorMessage]:
        heap = self._heap
        out = []
        while heap and heap[0][0] <= until_ns:
            t_ns, _, _, message = heapq.heappop(heap)
            self.released_until = t_ns
            if not heap or heap[0][0] != t_ns:
                self._kinds.pop(t_ns, None)
            out.append(message)
        return out

    def __len__(self) -> int:
        return len(self._heap) + len(self._current)


def _kind(message: SensorMessage) -> int:
    return message.kind


class DetectorStage:
    """Feeds creep-force estimates to the :class:`~rail_adhesion.detection.detector.Detector`
    (§8)."""

    def __init__(self, vehicle, track, config=None, position: TrainPosition | None = None
                 ) -> None:

        self._build = (vehicle, track, config)
        self.axle_load_n: float | None = None
        self.detector = Detector(vehicle, track, config)
        self.received = 0
        self.held = 0  # estimates not yet valid (§7.13), not judged
        # the outputs' chainage placed by the train's position (§7.14); None: the odometry's
        self.outputs = HeldOutputs(position) if position is not None else None

    def add_position(self, t_ns: int, odometry_m: float, latitude_deg: float,
                     longitude_deg: float) -> list:
        """A /train/position reading (odometry and fix, §7.14); the outputs it makes due."""
        if self.outputs is None:
            return []
        self.outputs.position.add_fix(int(t_ns), odometry_m, latitude_deg, longitude_deg)
        return self.outputs.release()

    def set_axle_load(self, load_n: float) -> bool:
        """A load-weigh reading (§7.10): before the first estimate the detector is rebuilt on
        the measured load (its friction limit μQ and preset slopes); later ones are not used."""
        vehicle, track, config = self._build
        if not plausible_load(float(vehicle.axle_load_n), float(load_n)):
            return False
        if self.axle_load_n == load_n:
            return True
        if self.received:
            return False
        self.axle_load_n = float(load_n)
        self.detector = Detector(vehicle_with_load(vehicle, load_n), track, config)
        return True

    def feed(self, t_s: float, chainage_m: float, lateral_force_n: float, yaw_moment_nm: float,
             creepage_y: float, creepage_x_left: float, covariance=None,
             response_log_likelihood=None, response_nis=None, longitudinal=None,
             valid: bool = True) -> list:
        """One estimate; ``valid`` false (not yet calibrated, §7.13): held, not judged."""
        self.received += 1
        if not valid:
            self.held += 1
            return []
        out = self.detector.update(t_s, chainage_m, lateral_force_n, yaw_moment_nm,
                                   creepage_y, creepage_x_left, covariance,
                                   response_log_likelihood=response_log_likelihood,
                                   response_nis=response_nis, longitudinal=longitudinal)
        return out if self.outputs is None else self.outputs.add(out)

    def finish(self) -> list:
        out = self.detector.finish()
        if self.outputs is None:
            return out
        return self.outputs.add(out) + self.outputs.release(all_=True)
