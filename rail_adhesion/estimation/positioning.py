"""The train's position from the odometry and the GNSS fixes (docs/estimator.md §7.14).

The odometry reports s_odo = distance × (1 + e), the tachometer's wheel radius being off by e
(0.5–2 %), so at 2 km it is 10–40 m out. The fixes (a few metres of noise each, but no drift)
are turned into a chainage z and a two-state Kalman filter tracks

    position = b + c · s_odo,     z_k = [1, s_odo,k] · [b, c]ᵀ + v_k,   v_k ~ N(0, σ_z²)

with b and c random walks in distance (``offset_drift_m2_per_m``, ``scale_drift_per_m``: the
odometry's slips and the wheel's wear), so that it follows a slow drift; c = 1 / (1 + e). With
q = 0 and a diffuse prior this is the recursive least-squares fit of the fixes against the
odometry, var(ĉ) = σ_z² / Σ(s_k − s̄)² (tests/test_positioning.py holds it to that).

How a fix becomes a chainage z:

* **with a track database**: the fix is projected on the database's centre line near the
  predicted position (:class:`FixProjector`). A database whose features lie d metres late has
  its first straight d longer; beyond it its plan is the true one moved by d along the first
  heading, so the projection reads the true chainage plus d (1 − cos θ), θ the track's heading
  against the first straight (≈ 0.03 d at 15°): the fix places the train in the railway's
  distance from the start, not in the database's feature chainage (which the map match of
  §7.11 tracks on its own);
* **without a database** only the distance between fixes is known: fixes every ``chord_m``
  of odometry are chained (:class:`ChordDistance`) and the summed chord lengths from the first
  fix on are the distance run (a chord of L on a curve of radius R is shorter than its arc by
  L³/(24 R²), 0.02 m for L = 200 m, R = 1500 m; the fixes' noise lengthens each chord by σ²/L
  on average, which is taken off).

The filter's mean and covariance after each fix are kept by stamp (:class:`TrainPosition`),
so that a reading can be placed with the filter as it was at the reading's time, whatever
order the consumer receives them in.
"""

from __future__ import annotations

import bisect
import functools
import math
from collections import deque
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rail_adhesion.config import Reader, default_config_dir, load_yaml
from rail_adhesion.physics.track import local_plane_radii_m

__all__ = [
    "ChordDistance",
    "FixProjector",
    "PositionFilter",
    "PositioningConfig",
    "TrainPosition",
    "compiled_filter_rounds_as_numpy",
    "load_positioning_config",
    "stamp_ns",
]


@dataclass(frozen=True)
class PositioningConfig:
    """config/positioning.yaml (every key documented there)."""

    enabled: bool = True
    fix_rate_hz: float = 10.0
    fix_noise_m: float = 4.0
    initial_offset_std_m: float = 5.0
    initial_scale_std: float = 0.02
    offset_drift_m2_per_m: float = 0.01
    scale_drift_per_m: float = 1.0e-9
    gate_sigma: float = 5.0
    search_m: float = 150.0
    max_lateral_m: float = 30.0
    chord_m: float = 200.0
    history_s: float = 3600.0


def load_positioning_config(path: str | Path | None = None) -> PositioningConfig:
    """Read and validate ``positioning.yaml`` (``None`` → the packaged one)."""
    path = Path(path) if path is not None else default_config_dir() / "positioning.yaml"
    rd = Reader(path.name)
    names = set(PositioningConfig.__dataclass_fields__)
    top = rd.mapping(load_yaml(path), "", {"positioning"}, set())
    m = rd.mapping(top["positioning"], "positioning", names, set())
    values: dict = {"enabled": rd.boolean(m["enabled"], "positioning.enabled")}
    for name in sorted(names - {"enabled", "scale_drift_per_m", "offset_drift_m2_per_m"}):
        values[name] = rd.number(m[name], f"positioning.{name}", gt=0)
    for name in ("scale_drift_per_m", "offset_drift_m2_per_m"):
        values[name] = rd.number(m[name], f"positioning.{name}", ge=0)
    if values["initial_scale_std"] > 0.2:
        raise rd.fail("positioning.initial_scale_std", "must be <= 0.2 (a 20 % odometry)")
    return PositioningConfig(**values)


class PositionFilter:
    """The two-state Kalman filter of position = b + c·s_odo (module docstring): the textbook
    predict (P += Q Δs) and update (Joseph form), in plain numpy."""

    def __init__(self, config: PositioningConfig) -> None:
        self.config = config
        self.x = np.array([0.0, 1.0])  # b [m], c [-]: the odometry as it reads
        self.P = np.diag([config.initial_offset_std_m ** 2, config.initial_scale_std ** 2])
        self._q = np.diag([config.offset_drift_m2_per_m, config.scale_drift_per_m])
        self._s_last: float | None = None
        self.accepted = 0
        self.rejected = 0

    def position(self, odometry_m: float) -> float:
        """b̂ + ĉ · s_odo [m]."""
        return float(self.x[0] + self.x[1] * odometry_m)

    def position_variance(self, odometry_m: float) -> float:
        """var(b̂ + ĉ s_odo) [m²]."""
        h = np.array([1.0, odometry_m])
        return float(h @ self.P @ h)

    def update(self, odometry_m: float, fix_chainage_m: float, noise_std_m: float) -> bool:
        """One fix z at odometry s: predict over the distance run since the last fix, then
        update unless the innovation is beyond ``gate_sigma`` of its standard deviation (a
        multipath fix, a fix off this line). True when the fix was used."""
        if self._s_last is not None:
            self.P = self.P + self._q * abs(odometry_m - self._s_last)
        self._s_last = odometry_m
        h = np.array([1.0, odometry_m])
        innovation = fix_chainage_m - float(h @ self.x)
        s = float(h @ self.P @ h) + noise_std_m ** 2
        if innovation ** 2 > self.config.gate_sigma ** 2 * s:
            self.rejected += 1
            return False
        k = self.P @ h / s
        self.x = self.x + k * innovation
        a = np.eye(2) - np.outer(k, h)
        self.P = a @ self.P @ a.T + np.outer(k, k) * noise_std_m ** 2
        self.accepted += 1
        return True

    def packed(self) -> np.ndarray:
        """The state as the compiled loop carries it (``positioning_kernel.FILTER_FIELDS``)."""
        s_last = math.nan if self._s_last is None else self._s_last
        return np.array([*self.x.tolist(), *self.P.ravel().tolist(), s_last, self.accepted,
                         self.rejected])

    def unpack(self, st: np.ndarray) -> None:
        """The state from :meth:`packed`'s form."""
        self.x, self.P = st[0:2].copy(), st[2:6].reshape(2, 2).copy()
        self._s_last = None if math.isnan(st[6]) else float(st[6])
        self.accepted, self.rejected = int(st[7]), int(st[8])


@functools.cache
def compiled_filter_rounds_as_numpy() -> bool:
    """Whether the compiled filter (``positioning_kernel``) gives :class:`PositionFilter`'s
    bits in this process: numpy's 2×2 products round as the BLAS kernel does, which the
    compiled loop follows for x86-64's OpenBLAS (one fused multiply–add per two-term sum).
    Checked once on a made-up run of fixes (a plain two-roundings sum differs in ≈ 3 of 4
    updates); where it fails the fixes go one by one through the reference."""
    from rail_adhesion.estimation import positioning_kernel as pk  # deferred: numba

    cfg = PositioningConfig()
    reference = PositionFilter(cfg)
    st = reference.packed()
    odometry = np.linspace(12.5, 2400.0, 24)
    fixes = 1.013 * odometry + 4.0 * np.sin(odometry)  # 1.3 % scale, metres of noise
    fixes[9] += 150.0  # one gated out
    for s, z in zip(odometry.tolist(), fixes.tolist(), strict=True):
        reference.update(s, z, cfg.fix_noise_m)
    none = np.empty(0)
    done = pk.take_fixes(st, odometry, none, none, fixes, none, none, none, cfg.search_m,
                         cfg.max_lateral_m, cfg.fix_noise_m ** 2, cfg.gate_sigma ** 2,
                         cfg.offset_drift_m2_per_m, cfg.scale_drift_per_m,
                         np.zeros(odometry.size, dtype=bool), np.empty((odometry.size, 5)), 0)
    return done == odometry.size and st.tolist() == reference.packed().tolist()


class FixProjector:
    """A fix (latitude, longitude) as a chainage of a track with a plan: the nearest node of
    its centre line (:meth:`~rail_adhesion.physics.track.Track.plan_nodes`, every ≈ 0.25 m)
    within ``search_m`` of a predicted chainage, refined on the segment from there; None when
    that point is farther than ``max_lateral_m`` from the fix."""

    def __init__(self, track, config: PositioningConfig) -> None:
        self.track, self.config = track, config
        self._grid, self._east, self._north = (np.ascontiguousarray(a, dtype=float)
                                               for a in track.plan_nodes())

    def nodes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The centre line's (chainage, east, north) nodes the fixes are projected on [m]."""
        return self._grid, self._east, self._north

    def chainage(self, lat_deg: float, lon_deg: float, predicted_m: float) -> float | None:
        east, north = self.track.en_of_latlon(lat_deg, lon_deg)
        if not (math.isfinite(east) and math.isfinite(north)):
            return None
        grid, w = self._grid, self.config.search_m
        i0 = int(np.searchsorted(grid, predicted_m - w, side="left"))
        i1 = int(np.searchsorted(grid, predicted_m + w, side="right"))
        if i1 - i0 < 2:
            return None
        ce, cn = self._east[i0:i1], self._north[i0:i1]
        d2 = (ce - east) ** 2 + (cn - north) ** 2
        i = min(int(np.argmin(d2)), d2.size - 2)
        te, tn = ce[i + 1] - ce[i], cn[i + 1] - cn[i]
        step = float(grid[i0 + i + 1] - grid[i0 + i])
        along = ((east - ce[i]) * te + (north - cn[i]) * tn) / (te * te + tn * tn)
        x = float(np.clip(grid[i0 + i] + along * step, 0.0, grid[-1]))
        lateral = abs((east - ce[i]) * tn - (north - cn[i]) * te) / math.hypot(te, tn)
        return x if lateral <= self.config.max_lateral_m else None


class ChordDistance:
    """Without a database: the distance run from the first fix, chained over fixes ``chord_m``
    of odometry apart (module docstring). A fix at least half a chord past the last chain
    node reads the chain's length plus its distance from that node; the node's own error
    cancels along the chain (the summed chords telescope), so each reading carries the error
    of its own fix and of the first one (which the filter's offset b takes up). The plane is
    the one tangent at the first fix."""

    def __init__(self, config: PositioningConfig) -> None:
        self.config = config
        self._origin: tuple[float, float] | None = None  # (lat, lon) of the first fix [deg]
        self._node: tuple[float, float, float] | None = None  # (odometry, east, north)
        self._radii = (math.nan, math.nan)  # the local plane's (meridian, parallel) radii [m]
        self._distance_m = 0.0  # the chain's length up to the node, from the first fix's odometry

    def _en(self, lat_deg: float, lon_deg: float) -> tuple[float, float]:
        # the ellipsoid's radii at the first fix: a sphere's mean radius would shorten every
        # distance at 52° N by ≈ 0.2 %, as much as the odometry's error
        lat0, lon0 = self._origin
        meridian, parallel = self._radii
        return math.radians(lon_deg - lon0) * parallel, math.radians(lat_deg - lat0) * meridian

    def chainage(self, lat_deg: float, lon_deg: float, odometry_m: float) -> float | None:
        """The chained distance at this fix (None within half a chord of the node)."""
        if self._origin is None:
            self._origin = (lat_deg, lon_deg)
            self._radii = local_plane_radii_m(lat_deg)
            self._node = (odometry_m, 0.0, 0.0)
            self._distance_m = odometry_m  # the run starts where the odometry says
            return None
        s0, e0, n0 = self._node
        run_m = odometry_m - s0
        if run_m < 0.5 * self.config.chord_m:
            return None
        east, north = self._en(lat_deg, lon_deg)
        # the fixes' noise lengthens a chord of L by σ²/L on average (2σ² across it, halved)
        chord = math.hypot(east - e0, north - n0)
        z = self._distance_m + chord - self.config.fix_noise_m ** 2 / max(chord, 1.0)
        if run_m >= self.config.chord_m:
            self._node, self._distance_m = (odometry_m, east, north), z
        return z


_EMPTY = np.empty(0)


def stamp_ns(t_s: float) -> int | None:
    """A stamp in seconds as integer nanoseconds (rounded: the same on every path); None for
    a non-finite one."""
    return round(t_s * 1e9) if math.isfinite(t_s) else None


class TrainPosition:
    """The position of the train as the detector reports it: fixes in (at the receiver's
    rate), the filter's state kept by stamp, readings placed with the state at their time.

    ``database`` is the track database (a :class:`~rail_adhesion.physics.track.Track` with a
    plan) or None (no database: chained fixes). Disabled (``config.enabled`` false) it
    reports the odometry unchanged."""

    def __init__(self, config: PositioningConfig, database=None) -> None:
        self.config = config
        self.filter = PositionFilter(config)
        self.database = database
        geo = database is not None and getattr(database, "geo_origin", None) is not None
        self._projector = FixProjector(database, config) if geo else None
        self._chords = None if geo else ChordDistance(config)
        self._period_ns = round(1e9 / config.fix_rate_hz)
        self._next_ns: int | None = None
        self.fix_time_ns: int | None = None  # the newest fix stamp taken in (used or not)
        # (stamp [s], b, c, var(b), cov(b, c), var(c)) after each fix used, oldest first, and
        # its stamp in integer ns: a reading's float stamp may differ by an ulp between paths
        # (sec + 1e-9 nanosec against ns × 1e-9), so the look-up rounds it to ns first
        self._times: deque[int] = deque()
        self._states: deque[tuple] = deque()

    def add_fix(self, t_ns: int, odometry_m: float, lat_deg: float, lon_deg: float) -> None:
        """A /train/position reading (its odometry and fix). Only the first reading of each
        receiver period is a fix; readings must come in stamp order."""
        self.fix_time_ns = t_ns
        if not self.config.enabled or (self._next_ns is not None and t_ns < self._next_ns):
            return
        self._take_fix(t_ns, odometry_m, lat_deg, lon_deg)

    def add_fixes(self, t_ns, odometry_m, lat_deg, lon_deg) -> None:
        """Readings in stamp order, taken as :meth:`add_fix` one by one takes them: only the
        first reading of each receiver period reaches the filter (found here at once), the
        fixes then through the compiled loop (:meth:`_take_fixes`)."""
        t = np.asarray(t_ns, dtype=np.int64)
        if not t.size:
            return
        if np.any(t[1:] < t[:-1]):  # out of order: add_fix's own rule, reading by reading
            for args in zip(t.tolist(), odometry_m, lat_deg, lon_deg, strict=True):
                self.add_fix(*args)
            return
        if self.config.enabled:
            period = t // self._period_ns
            first = np.ones(t.size, dtype=bool)
            first[1:] = period[1:] != period[:-1]
            if self._next_ns is not None:
                first &= t >= self._next_ns
            k = np.flatnonzero(first)
            if k.size:
                self._take_fixes(t[k], *(np.asarray(a, dtype=float)[k]
                                         for a in (odometry_m, lat_deg, lon_deg)))
        self.fix_time_ns = int(t[-1])

    def _take_fix(self, t_ns: int, odometry_m: float, lat_deg: float, lon_deg: float) -> None:
        """The first reading of a receiver period: a fix for the filter, if it has one."""
        self._next_ns = (t_ns // self._period_ns + 1) * self._period_ns
        if not (math.isfinite(odometry_m) and math.isfinite(lat_deg)
                and math.isfinite(lon_deg)):
            return
        if self._projector is not None:
            z = self._projector.chainage(lat_deg, lon_deg, self.filter.position(odometry_m))
        else:
            z = self._chords.chainage(lat_deg, lon_deg, odometry_m)
        self._use_fix(t_ns, odometry_m, z)

    def _use_fix(self, t_ns: int, odometry_m: float, z: float | None) -> None:
        """A fix's chainage ``z`` (None: none) into the filter, its state kept if it was used."""
        if z is None or not self.filter.update(odometry_m, z, self.config.fix_noise_m):
            return
        x, p = self.filter.x, self.filter.P
        self._keep([int(t_ns)], [(float(x[0]), float(x[1]), float(p[0, 0]), float(p[0, 1]),
                                  float(p[1, 1]))])

    def _keep(self, t_ns: list[int], states) -> None:
        """The filter's (b, c, var b, cov bc, var c) after the fixes used at ``t_ns`` (in
        order), those older than ``history_s`` before the last dropped."""
        self._times.extend(t_ns)
        self._states.extend((t * 1e-9, *state) for t, state in zip(t_ns, states, strict=True))
        while self._times and self._times[0] < t_ns[-1] - self.config.history_s * 1e9:
            self._times.popleft()
            self._states.popleft()

    def _take_fixes(self, t_ns, odometry_m, lat_deg, lon_deg) -> None:
        """Receiver periods' first readings (arrays, in stamp order), taken as :meth:`_take_fix`
        takes them one by one: the finite ones through ``positioning_kernel.take_fixes``, a
        fix it leaves undecided on the reference path (where the compiled filter does not
        round as numpy does here: every fix, :func:`compiled_filter_rounds_as_numpy`)."""
        if not compiled_filter_rounds_as_numpy():
            for args in zip(t_ns.tolist(), odometry_m.tolist(), lat_deg.tolist(),
                            lon_deg.tolist(), strict=True):
                self._take_fix(*args)
            return
        from rail_adhesion.estimation import positioning_kernel as pk  # deferred: numba

        self._next_ns = (int(t_ns[-1]) // self._period_ns + 1) * self._period_ns
        finite = np.isfinite(odometry_m) & np.isfinite(lat_deg) & np.isfinite(lon_deg)
        t, s, lat, lon = t_ns[finite], odometry_m[finite], lat_deg[finite], lon_deg[finite]
        fixes = self._compiled_fixes(s, lat, lon)
        cfg = self.config
        start, used, states = 0, np.zeros(t.size, dtype=bool), np.empty((t.size, 5))
        while start < t.size:
            st = self.filter.packed()
            stop = pk.take_fixes(st, s, *fixes, cfg.search_m, cfg.max_lateral_m,
                                 cfg.fix_noise_m ** 2, cfg.gate_sigma ** 2,
                                 cfg.offset_drift_m2_per_m, cfg.scale_drift_per_m, used,
                                 states, start)
            self.filter.unpack(st)
            kept = np.flatnonzero(used[start:stop]) + start
            if kept.size:
                self._keep(t[kept].tolist(), states[kept].tolist())
            if stop < t.size:  # at a threshold: the reference decides
                z = fixes[2][stop] if self._projector is None else self._projector.chainage(
                    float(lat[stop]), float(lon[stop]), self.filter.position(float(s[stop])))
                self._use_fix(int(t[stop]), float(s[stop]), None if z is None or math.isnan(z)
                              else float(z))
            start = stop + 1

    def _compiled_fixes(self, odometry_m, lat_deg, lon_deg) -> tuple:
        """The fixes as ``positioning_kernel.take_fixes`` takes them: (east, north, chainage,
        the centre line's nodes): with a database the fixes in the plan's east/north, else
        their chained distances (NaN: none; the chain goes on from fix to fix whatever the
        filter makes of them)."""
        if self._projector is not None:
            east, north = self.database.en_of_latlon(lat_deg, lon_deg)
            return (np.asarray(east, dtype=float), np.asarray(north, dtype=float), _EMPTY,
                    *self._projector.nodes())
        z = [self._chords.chainage(*fix) for fix in zip(
            lat_deg.tolist(), lon_deg.tolist(), odometry_m.tolist(), strict=True)]
        return (_EMPTY, _EMPTY, np.array([math.nan if c is None else c for c in z]), _EMPTY,
                _EMPTY, _EMPTY)

    def state_at(self, t_s: float) -> tuple | None:
        """The filter's (stamp, b, c, var b, cov bc, var c) after the last fix at or before
        ``t_s``; None before the first fix used."""
        t_ns = stamp_ns(t_s)
        if t_ns is None:  # no time: no state (the odometry)
            return None
        i = bisect.bisect_right(self._times, t_ns)
        return self._states[i - 1] if i else None

    def chainage(self, odometry_m: float, t_s: float) -> float:
        """The reading at odometry ``odometry_m`` taken at ``t_s``, placed with the filter's
        state then (the odometry itself before the first fix)."""
        st = self.state_at(t_s)
        return float(odometry_m) if st is None else st[1] + st[2] * odometry_m

    def std_m(self, odometry_m: float, t_s: float) -> float:
        """1σ of :meth:`chainage` [m] (NaN before the first fix)."""
        st = self.state_at(t_s)
        if st is None:
            return math.nan
        _, _, _, pbb, pbc, pcc = st
        return math.sqrt(max(pbb + 2.0 * odometry_m * pbc + odometry_m ** 2 * pcc, 0.0))
