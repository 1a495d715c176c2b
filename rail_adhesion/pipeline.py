"""Message-level stages shared by the offline engine and the ROS nodes (no ROS imports).

A stage receives the contents of one message at a time — what a node's subscription callback
gets — and calls the core. The ROS estimator node and the offline engine feed the same stage
in the same order, so they produce the same numbers.

Order within one time stamp (also the reorder buffer's tie-break): position first (it carries
the chainage and speed the track database is read at), then the wheelset IMU, the suspended-mass
IMU and the suspension deflection.
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Iterator
from dataclasses import dataclass

from rail_adhesion.estimator import CreepForceEstimate, CreepForceEstimator, EstimatorConfig

POSITION, WHEELSET_IMU, BOGIE_IMU, DEFLECTION = 0, 1, 2, 3
KIND_NAMES = {POSITION: "position", WHEELSET_IMU: "wheelset_imu", BOGIE_IMU: "bogie_imu",
              DEFLECTION: "deflection"}


@dataclass(frozen=True)
class SensorMessage:
    """The contents of one sensor message: its kind, stamp and readings (SI units)."""

    kind: int
    t_ns: int
    a: float  # position: chainage [m]; IMU: yaw rate [rad/s]; deflection: lateral [m]
    b: float  # position: speed [m/s]; IMU: lateral specific force [m/s²]; deflection: yaw [rad]


class EstimatorStage:
    """Feeds sensor messages to the :class:`CreepForceEstimator` (§7).

    The filter starts at the first position message (it needs chainage and speed to look the
    track up). Returns an estimate after every applied IMU or deflection message, None for
    position messages and for messages that could not be applied (counted).
    """

    def __init__(self, vehicle, track, config: EstimatorConfig | None = None,
                 rate_hz: float | None = None) -> None:
        rates = None
        if rate_hz is not None:
            from rail_adhesion.estimator_model import SENSOR_BLOCKS

            rates = {name: float(rate_hz) for name in SENSOR_BLOCKS if name != "lateral_pseudo"}
        self.estimator = CreepForceEstimator(vehicle, config, track, sensor_rates_hz=rates)
        self.enabled = set(self.estimator.sensors)
        self.chainage_m = math.nan
        self.speed_mps = math.nan
        self.received = dict.fromkeys(KIND_NAMES, 0)
        self.applied = dict.fromkeys(KIND_NAMES, 0)

    def _readings(self, message: SensorMessage) -> dict[str, float]:
        if message.kind == WHEELSET_IMU:
            names = ("wheelset_gyro", "wheelset_accelerometer")
            values = (message.a, message.b)
        elif message.kind == BOGIE_IMU:
            names, values = ("bogie_accelerometer",), (message.b,)
        else:
            names = ("suspension_lateral_deflection", "suspension_yaw_deflection")
            values = (message.a, message.b)
        return {n: v for n, v in zip(names, values, strict=True) if n in self.enabled}

    def feed(self, message: SensorMessage) -> CreepForceEstimate | None:
        self.received[message.kind] += 1
        if message.kind == POSITION:
            self.chainage_m, self.speed_mps = message.a, message.b
            self.applied[POSITION] += 1
            return None
        if math.isnan(self.chainage_m):
            return None  # no position yet: the track inputs are unknown
        readings = self._readings(message)
        if not readings:
            return None
        estimate = self.estimator.process_many(readings, message.t_ns * 1e-9, self.chainage_m,
                                               self.speed_mps)
        if estimate is not None:
            self.applied[message.kind] += 1
        return estimate


    def feed_group(self, messages) -> CreepForceEstimate | None:
        """All messages of one time stamp, in order; the estimate after the last of them."""
        estimate = None
        for message in messages:
            out = self.feed(message)
            if out is not None:
                estimate = out
        return estimate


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
    """Releases messages in (stamp, kind) order once they are older than the newest by
    ``window_ns``: topics arrive independently, the filter must see them in time order."""

    def __init__(self, window_ns: int) -> None:
        self.window_ns = int(window_ns)
        self._heap: list[tuple[int, int, int, SensorMessage]] = []
        self._counter = itertools.count()
        self._newest = -(2**63)
        self.released_until = -(2**63)
        self.late = 0

    def push(self, message: SensorMessage) -> Iterator[SensorMessage]:
        """Add a message; yield every message that is now due."""
        if message.t_ns < self.released_until:
            self.late += 1  # older than what was already released: would go back in time
            return
        heapq.heappush(self._heap, (message.t_ns, message.kind, next(self._counter), message))
        self._newest = max(self._newest, message.t_ns)
        yield from self._release(self._newest - self.window_ns)

    def flush(self) -> Iterator[SensorMessage]:
        yield from self._release(2**63 - 1)

    def _release(self, until_ns: int) -> Iterator[SensorMessage]:
        while self._heap and self._heap[0][0] <= until_ns:
            t_ns, _, _, message = heapq.heappop(self._heap)
            self.released_until = t_ns
            yield message

    def __len__(self) -> int:
        return len(self._heap)


class DetectorStage:
    """Feeds creep-force estimates to the :class:`~rail_adhesion.detector.Detector` (§8)."""

    def __init__(self, vehicle, track, config=None) -> None:
        from rail_adhesion.detector import Detector

        self.detector = Detector(vehicle, track, config)
        self.received = 0

    def feed(self, t_s: float, chainage_m: float, lateral_force_n: float, yaw_moment_nm: float,
             creepage_y: float, creepage_x_left: float, covariance=None) -> list:
        self.received += 1
        return self.detector.update(t_s, chainage_m, lateral_force_n, yaw_moment_nm,
                                    creepage_y, creepage_x_left, covariance)

    def finish(self) -> list:
        return self.detector.finish()
