"""The train's position in the detector's outputs, on every path (docs/estimator.md §7.14).

The detector bins and judges on the odometry's chainage (its windows and rules are the
odometry's); what it *reports* — a window's chainage, an event's start, end and their
latitude/longitude — is placed by :class:`~rail_adhesion.estimation.positioning.
TrainPosition` from the /train/position readings (odometry and fix), with the filter's state
at the output's own stamp. So the offline engine (a whole run at once), the streamed engine
and the offline replay (part by part) and the detector node (message by message, outputs held
until the fixes up to their stamp are in) give the same numbers.
"""

from __future__ import annotations

import dataclasses
from collections import deque

import numpy as np

from rail_adhesion.detection.outputs import AdhesionEvent, AdhesionState
from rail_adhesion.estimation.positioning import (
    PositioningConfig,
    TrainPosition,
    load_positioning_config,
    stamp_ns,
)
from rail_adhesion.sim.sensors import GNSS_ERRORS

__all__ = ["HeldOutputs", "feed_fixes", "fix_latlon", "place_outputs", "place_run_outputs",
           "run_chainage", "train_position"]


def train_position(database, track_source: str = "database",
                   config: PositioningConfig | None = None) -> TrainPosition:
    """The position tracker of a run: fixes projected on the database, or chained without
    one (``track_source`` "on_board": the train has no database)."""
    cfg = config if config is not None else load_positioning_config()
    return TrainPosition(cfg, None if track_source == "on_board" else database)


def fix_latlon(run, lo: int = 0, hi: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The fix /train/position carries for samples ``lo``..``hi``-1 of a simulated run: with a
    scenario ``positioning`` block the GNSS one (true position + the receiver's error), else
    the database's latitude/longitude at the odometry chainage."""
    r = run.readings
    hi = len(r["odometry_chainage"]) if hi is None else hi
    if GNSS_ERRORS[0] in r:
        return run.scenario.track.latlon(run.truth.chainage_m[lo:hi],
                                         r[GNSS_ERRORS[0]][lo:hi], r[GNSS_ERRORS[1]][lo:hi])
    x = np.asarray(r["odometry_chainage"][lo:hi], dtype=float)
    return run.scenario.database_track.latlon(x)


def feed_fixes(position: TrainPosition, t_ns, odometry_m, lat_deg, lon_deg) -> None:
    """Readings in stamp order into ``position`` (only one per receiver period is a fix)."""
    position.add_fixes(t_ns, np.asarray(odometry_m, dtype=float),
                       np.asarray(lat_deg, dtype=float), np.asarray(lon_deg, dtype=float))


def run_readings(run, stamps_ns) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(stamps [ns], odometry, latitude, longitude) of a simulated run's /train/position."""
    lat, lon = fix_latlon(run)
    return (np.asarray(stamps_ns, dtype=np.int64),
            np.asarray(run.readings["odometry_chainage"], dtype=float),
            np.asarray(lat, dtype=float), np.asarray(lon, dtype=float))


def place_run_outputs(outputs: list, run, stamps_ns,
                      config: PositioningConfig | None = None) -> list:
    """A whole run's detector outputs placed as the streamed paths place them: the readings
    fed up to each output's stamp, then the output placed (so the tracker's bounded history
    is never asked for a state it has dropped)."""
    position = train_position(run.scenario.database_track, run.track_source, config)
    if not position.config.enabled:
        return outputs
    readings = _RunReadings(position, run, stamps_ns)
    placed = []
    for out in outputs:
        t_out = stamp_ns(out.stamp_s)
        if t_out is not None:
            readings.feed_until(t_out)
        placed.append(_placed(out, position))
    return placed


def run_chainage(run, stamps_ns, t_ns, odometry_m,
                 config: PositioningConfig | None = None) -> np.ndarray:
    """The placed chainage of readings at (``t_ns``, ``odometry_m``), in stamp order: what the
    train reported as its position then (the odometry where positioning is off)."""
    position = train_position(run.scenario.database_track, run.track_source, config)
    x = np.asarray(odometry_m, dtype=float)
    if not position.config.enabled:
        return x.copy()
    readings = _RunReadings(position, run, stamps_ns)
    out = np.empty_like(x)
    for i, (t, s) in enumerate(zip(np.asarray(t_ns).tolist(), x.tolist(), strict=True)):
        readings.feed_until(t)
        out[i] = position.chainage(s, t * 1e-9)
    return out


class _RunReadings:
    """A simulated run's /train/position readings, fed into a position tracker in stamp order
    up to a given stamp."""

    def __init__(self, position: TrainPosition, run, stamps_ns) -> None:
        self.position = position
        self._t, self._odometry, self._lat, self._lon = run_readings(run, stamps_ns)
        self._next = 0

    def feed_until(self, t_ns: int) -> None:
        """Every reading stamped at or before ``t_ns`` not fed yet."""
        k = self._next
        end = k + int(np.searchsorted(self._t[k:], t_ns, side="right"))
        if end > k:
            self.position.add_fixes(self._t[k:end], self._odometry[k:end], self._lat[k:end],
                                    self._lon[k:end])
        self._next = end


def place_outputs(outputs: list, position: TrainPosition) -> list:
    """The detector's outputs with their chainages placed by ``position`` at each output's
    stamp, and an event's latitude/longitude the database's at the placed chainages (kept as
    the detector gave them without a database). Disabled: the outputs as they are."""
    if not position.config.enabled:
        return outputs
    return [_placed(out, position) for out in outputs]


def _placed(out, position: TrainPosition):
    t = out.stamp_s
    if isinstance(out, AdhesionState):
        return dataclasses.replace(out, chainage_m=position.chainage(out.chainage_m, t),
                                   window_start_m=position.chainage(out.window_start_m, t))
    if isinstance(out, AdhesionEvent):
        x0 = position.chainage(out.start_chainage_m, t)
        x1 = position.chainage(out.end_chainage_m, t)
        lat0, lon0, lat1, lon1 = (out.latitude_deg, out.longitude_deg, out.end_latitude_deg,
                                  out.end_longitude_deg)
        db = position.database
        if db is not None and getattr(db, "geo_origin", None) is not None:
            lat, lon = db.latlon(np.array([x0, x1]))
            lat0, lat1, lon0, lon1 = float(lat[0]), float(lat[1]), float(lon[0]), float(lon[1])
        return dataclasses.replace(out, start_chainage_m=x0, end_chainage_m=x1,
                                   latitude_deg=lat0, longitude_deg=lon0,
                                   end_latitude_deg=lat1, end_longitude_deg=lon1)
    return out


class HeldOutputs:
    """The detector node's outputs, each held until the fixes up to its stamp are in (a
    reading on another topic may arrive after the estimate that completed a window), then
    placed as :func:`place_outputs` places them; ``release(all_=True)`` at the end."""

    def __init__(self, position: TrainPosition) -> None:
        self.position = position
        self._held: deque = deque()
        self.unplaced = 0  # outputs released without the position reading of their stamp

    def add(self, outputs: list) -> list:
        """Hold ``outputs``; the outputs now due, placed, in their order."""
        self._held.extend(outputs)
        return self.release()

    def release(self, all_: bool = False) -> list:
        if not self.position.config.enabled:
            out, self._held = list(self._held), deque()
            return out
        t_fix = self.position.fix_time_ns
        due = []
        while self._held and (all_ or self._due(self._held[0], t_fix)):
            due.append(_placed(self._held.popleft(), self.position))
        return due

    def release_unplaced(self) -> list:
        """Every held output: those due as :meth:`release` gives them, the rest placed on the
        position as it stands (the odometry carried on from the last fix), counted in
        ``unplaced`` — for a position topic that has stopped, so the detector is not silenced."""
        due = self.release()
        rest = self.release(all_=True)
        self.unplaced += len(rest)
        return due + rest

    @staticmethod
    def _due(out, t_fix: int | None) -> bool:
        """The readings up to the output's stamp are in (an output without a finite stamp is
        due at once: no state is looked up for it)."""
        t = stamp_ns(out.stamp_s)
        return t is None or (t_fix is not None and t <= t_fix)

    def __len__(self) -> int:
        return len(self._held)
