"""The driver's speed demand along the route: points of chainage and speed, stops with a dwell.

Between two points the acceleration is constant, so the square of the speed is linear in
chainage (docs/physics.md §5.4):

    v(s)² = v₀² + (v₁² − v₀²)(s − s₀)/(s₁ − s₀),   a = (v₁² − v₀²) / (2 (s₁ − s₀)).

A point with speed 0 is a stop, held for its ``dwell_s`` before the next segment starts. After
the last point the demand stays at the last point's speed. The profile is what the driver asks
for; the simulated train follows it as the adhesion allows.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from typing import Any, NamedTuple

from rail_adhesion.config import ConfigError, Reader

__all__ = ["ProfilePoint", "SpeedProfile"]


class ProfilePoint(NamedTuple):
    chainage_m: float
    speed_mps: float
    dwell_s: float = 0.0


class SpeedProfile:
    """A validated speed profile (:func:`SpeedProfile.read` from a scenario's list)."""

    def __init__(self, points: Sequence[ProfilePoint]) -> None:
        self.points = tuple(points)
        self._chainages = [p.chainage_m for p in self.points]
        # the time at which each point is reached (and, for a stop, left), ideal driver
        self._arrive_s, self._leave_s = self._timetable()

    # -- reading ---------------------------------------------------------------------------
    @classmethod
    def read(cls, value: Any, source: str, key: str = "speed_profile") -> SpeedProfile:
        """The profile of a scenario's ``speed_profile`` list; :class:`ConfigError` naming
        the point and field otherwise (first point at 0, chainages increasing, speeds ≥ 0,
        no segment from a stop to a stop)."""
        rd = Reader(source)
        if not isinstance(value, list) or not value:
            raise rd.fail(key, "expected a non-empty list of {chainage_m, speed_mps[, dwell_s]}")
        points = []
        for i, item in enumerate(value):
            k = f"{key}[{i}]"
            rd.mapping(item, k, {"chainage_m", "speed_mps"}, {"dwell_s"})
            points.append(ProfilePoint(
                rd.number(item["chainage_m"], f"{k}.chainage_m", ge=0.0),
                rd.number(item["speed_mps"], f"{k}.speed_mps", ge=0.0, le=150.0),
                rd.number(item.get("dwell_s", 0.0), f"{k}.dwell_s", ge=0.0, le=86400.0)))
        cls._check_order(rd, points, key)
        return cls(points)

    @staticmethod
    def _check_order(rd: Reader, points: list[ProfilePoint], key: str) -> None:
        if points[0].chainage_m != 0.0:
            raise rd.fail(f"{key}[0].chainage_m", "the first point must be at chainage 0")
        for i in range(1, len(points)):
            a, b = points[i - 1], points[i]
            if not b.chainage_m > a.chainage_m:
                raise rd.fail(f"{key}[{i}].chainage_m",
                              f"must be greater than the previous point's ({a.chainage_m:g} m)")
            if a.speed_mps == 0.0 and b.speed_mps == 0.0:
                raise rd.fail(f"{key}[{i}].speed_mps",
                              "a segment from a stop to a stop never moves")
        if len(points) == 1 and points[0].speed_mps == 0.0:
            raise rd.fail(f"{key}[0].speed_mps", "a profile of one stop never moves")

    @classmethod
    def constant(cls, speed_mps: float) -> SpeedProfile:
        """The profile of a constant speed (a scenario's ``speed_mps``)."""
        if not speed_mps > 0.0:
            raise ConfigError("speed profile", "speed_mps", "must be > 0")
        return cls([ProfilePoint(0.0, float(speed_mps))])

    # -- the demand along the route ----------------------------------------------------------
    def _segment(self, chainage_m: float) -> int:
        """Index i of the segment [s_i, s_{i+1}) holding the chainage (last: beyond the end)."""
        return max(bisect.bisect_right(self._chainages, chainage_m) - 1, 0)

    def speed_at(self, chainage_m: float) -> float:
        """Demanded speed [m/s] at a chainage: v² linear between the points."""
        i = self._segment(chainage_m)
        if i == len(self.points) - 1:
            return self.points[-1].speed_mps
        a, b = self.points[i], self.points[i + 1]
        f = (chainage_m - a.chainage_m) / (b.chainage_m - a.chainage_m)
        return math.sqrt(max(a.speed_mps ** 2 + (b.speed_mps ** 2 - a.speed_mps ** 2) * f, 0.0))

    def acceleration_at(self, chainage_m: float) -> float:
        """Demanded acceleration [m/s²] at a chainage (constant within a segment; 0 beyond
        the last point)."""
        i = self._segment(chainage_m)
        if i == len(self.points) - 1:
            return 0.0
        a, b = self.points[i], self.points[i + 1]
        return (b.speed_mps ** 2 - a.speed_mps ** 2) / (2.0 * (b.chainage_m - a.chainage_m))

    def stop_at(self, chainage_m: float, tolerance_m: float = 0.0) -> ProfilePoint | None:
        """The stop (a point of speed 0) within ``tolerance_m`` of a chainage, if any."""
        for p in self.points:
            if p.speed_mps == 0.0 and abs(p.chainage_m - chainage_m) <= tolerance_m:
                return p
        return None

    @property
    def is_constant(self) -> bool:
        return len(self.points) == 1

    @property
    def max_speed_mps(self) -> float:
        return max(p.speed_mps for p in self.points)

    # -- the ideal driver's timetable --------------------------------------------------------
    @staticmethod
    def segment_time_s(length_m: float, v0_mps: float, v1_mps: float) -> float:
        """Time over a segment at constant acceleration: 2L/(v₀ + v₁) (the mean speed of a
        constant acceleration is the mean of its end speeds)."""
        return 2.0 * length_m / (v0_mps + v1_mps)

    def _timetable(self) -> tuple[list[float], list[float]]:
        arrive, leave, t = [], [], 0.0
        for i, p in enumerate(self.points):
            if i > 0:
                a = self.points[i - 1]
                t += self.segment_time_s(p.chainage_m - a.chainage_m, a.speed_mps, p.speed_mps)
            arrive.append(t)
            t += p.dwell_s if p.speed_mps == 0.0 else 0.0
            leave.append(t)
        return arrive, leave

    def time_at(self, chainage_m: float) -> float:
        """When the ideal driver (who meets the demand exactly) passes a chainage [s]; at a
        stop, the time of arrival."""
        i = self._segment(chainage_m)
        a = self.points[i]
        d = chainage_m - a.chainage_m
        if d <= 0.0:
            return self._arrive_s[i]
        v0, v1 = a.speed_mps, self.speed_at(chainage_m)
        return self._leave_s[i] + self.segment_time_s(d, v0, v1)

    def duration_s(self, route_length_m: float) -> float:
        """The ideal driver's time over a route of this length (a stop at its end included
        without its dwell); inf when the demand stops short of the route's end for good."""
        last = self.points[-1]
        if last.chainage_m < route_length_m and last.speed_mps == 0.0:
            return math.inf
        return self.time_at(route_length_m)
