"""On-board curvature and cant, map matching of the track database (docs/estimator.md §7.11).

The vehicle measures its track (§7.11.1): the suspended mass is yaw-fixed to the track, so its
gyro reads z = −Vκ cos θ_c and κ̂ = −z/V; its lateral accelerometer reads ÿ_s − a_nc, so in
steady running a_nc ≈ −z_acc and, with a_nc = V²κ − gθ_c, θ̂_c = (V²κ̂ + z_acc)/g. Both are averaged
per metre of odometry chainage and low-passed over ``filter_length_m`` (a first-order filter in
distance, causal).

Map matching (§7.11.2) aligns the database with κ̂: every ``update_every_m`` the last
``window_m`` of κ̂ are compared with the database curvature, low-passed by the same filter and
shifted by d, over d within ±``max_offset_m``; the best d (least squares with a fitted scale c,
parabolic sub-metre refinement) is a measurement of the chainage offset with the variance of a
least-squares shift estimate, σ²/Σ(c κ′)², fused into a tracked offset (a random walk in
distance: odometry drifts). The radius scale is the running least-squares ratio of κ̂ to the
shifted database κ inside curves, the cant offset the running mean of θ̂_c − θ_c,db there.

Everything at a grid cell uses what was measured before it, so a whole run's profile computed at
once equals the causal one. :class:`GridTrack` holds a profile on the odometry grid in the form
every track consumer reads (:class:`~rail_adhesion.estimation.track_inputs.TrackLookup` takes its
breakpoints; the auto-zero its straight/curve cells).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

import numpy as np
from numpy.typing import NDArray

from rail_adhesion.config import Reader, default_config_dir, load_yaml

__all__ = [
    "SOURCES",
    "GridTrack",
    "MatchResult",
    "TrackMatchConfig",
    "grid_track",
    "load_track_match_config",
    "match_database",
    "onboard_profile",
]

#: Where the track inputs come from (TrackEstimate.source): the database as stored, the
#: database aligned with the on-board estimate, the on-board estimate alone.
SOURCES = ("database", "matched", "on_board")


@dataclass(frozen=True)
class TrackMatchConfig:
    """``config/track_matching.yaml`` (units and reasons there)."""

    source: str = "database"
    grid_m: float = 1.0
    filter_length_m: float = 10.0
    min_speed_mps: float = 2.0
    window_m: float = 600.0
    update_every_m: float = 25.0
    max_offset_m: float = 60.0
    initial_offset_std_m: float = 30.0
    offset_drift_m2pm: float = 0.01
    min_curvature_per_m: float = 2.0e-4
    straight_curvature_per_m: float = 5.0e-5
    bias_memory_m: float = 200.0
    cant_reach_m: float = 300.0
    offset_slew: float = 0.3
    aligned_offset_std_m: float = 2.0


def load_track_match_config(path: str | Path | None = None) -> TrackMatchConfig:
    """Read and validate ``track_matching.yaml`` (``None`` → the packaged one)."""
    path = Path(path) if path is not None else default_config_dir() / "track_matching.yaml"
    rd = Reader(path.name)
    fields = {f: getattr(TrackMatchConfig, f) for f in TrackMatchConfig.__dataclass_fields__}
    top = rd.mapping(load_yaml(path), "", {"track_matching"}, set())
    m = rd.mapping(top["track_matching"], "track_matching", set(fields), set())
    values = {"source": rd.choice(m["source"], "track_matching.source", SOURCES)}
    for name in fields:
        if name != "source":
            values[name] = rd.number(m[name], f"track_matching.{name}", gt=0)
    if values["window_m"] <= 2 * values["max_offset_m"]:
        raise rd.fail("track_matching.window_m", "must exceed 2 × max_offset_m")
    if values["grid_m"] > values["filter_length_m"]:
        raise rd.fail("track_matching.grid_m", "must not exceed filter_length_m")
    return TrackMatchConfig(**values)


def _lfilter():
    """``scipy.signal.lfilter``, imported on first use: importing scipy.signal (it imports
    scipy.stats) costs ≈ 1.4 s of CPU, most of every command's start-up, and only the on-board
    track matching filters with it."""
    from scipy.signal import lfilter  # deferred: scipy.signal, ≈ 1.4 s of start-up

    return lfilter


def _lowpass(u: NDArray, grid_m: float, length_m: float, initial: float = 0.0) -> NDArray:
    """First-order low-pass in distance on a uniform grid: y_k = y_{k-1} + α (u_k − y_{k-1})."""
    lfilter = _lfilter()
    alpha = grid_m / (length_m + grid_m)
    y, _ = lfilter([alpha], [1.0, alpha - 1.0], u, zi=[(1.0 - alpha) * initial])
    return y


@dataclass(frozen=True)
class OnboardProfile:
    """The on-board estimate on the odometry grid: cell ``k`` holds what was measured in cell
    k − 1 (causal by one cell); NaN-free (cells without samples hold the last value)."""

    grid_m: NDArray[np.float64]  # cell starts [m]
    curvature_per_m: NDArray[np.float64]
    cant_rad: NDArray[np.float64]
    speed_mps: NDArray[np.float64]


def _cell_means(cell: NDArray, values: NDArray, n: int) -> NDArray:
    """Mean of ``values`` per cell index (NaN where a cell got no sample)."""
    total = np.bincount(cell, weights=values, minlength=n)[:n]
    count = np.bincount(cell, minlength=n)[:n]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count > 0, total / np.maximum(count, 1), np.nan)


def _fill_forward(a: NDArray, first: float = 0.0) -> NDArray:
    ok = np.isfinite(a)
    idx = np.where(ok, np.arange(a.size), 0)
    np.maximum.accumulate(idx, out=idx)
    out = np.where(ok[idx], a[idx], first)
    return out


def onboard_profile(chainage_m, speed_mps, gyro_radps, accel_mps2, config: TrackMatchConfig,
                    gravity_mps2: float = 9.81) -> OnboardProfile:
    """κ̂ and θ̂_c from the suspended mass's gyro and lateral accelerometer (module docstring).

    The accelerometer's offset is learnt on straight cells (|κ̂| and |θ̂_c| below the straight
    thresholds) with a memory of ``bias_memory_m``, from the cells before."""
    x = np.asarray(chainage_m, float)
    v = np.asarray(speed_mps, float)
    moving = v >= config.min_speed_mps
    g = config.grid_m
    n = max(1, math.floor(max(float(np.nanmax(x)) if x.size else 0.0, 0.0) / g) + 2)
    cell = np.clip(np.floor(np.maximum(x, 0.0) / g).astype(np.int64), 0, n - 1)
    kappa_raw = np.where(moving, -np.asarray(gyro_radps, float) / np.maximum(v, 1e-6), np.nan)
    acc = np.where(moving, np.asarray(accel_mps2, float), np.nan)
    sel = np.isfinite(kappa_raw)
    k_cell = _fill_forward(_cell_means(cell[sel], kappa_raw[sel], n))
    a_cell = _fill_forward(_cell_means(cell[sel], acc[sel], n))
    v_cell = _fill_forward(_cell_means(cell[sel], v[sel], n))
    k_lp = _lowpass(k_cell, g, config.filter_length_m)
    a_lp = _lowpass(a_cell, g, config.filter_length_m)
    bias = _straight_bias(k_lp, a_lp, config)
    theta = (v_cell**2 * k_lp + (a_lp - bias)) / gravity_mps2
    # causal by one cell: cell k gets the estimate at the end of cell k − 1
    shift = np.concatenate([[0.0], k_lp[:-1]]), np.concatenate([[0.0], theta[:-1]])
    return OnboardProfile(np.arange(n) * g, shift[0], shift[1], v_cell)


def _straight_bias(k_lp, a_lp, config: TrackMatchConfig) -> NDArray:
    """The accelerometer offset known at each cell: the running mean of its reading over the
    straight cells before it (forgetting over ``bias_memory_m``)."""
    # straight by curvature alone: the offset itself would make a straight look canted
    w = (np.abs(k_lp) < config.straight_curvature_per_m).astype(float)
    decay = math.exp(-config.grid_m / config.bias_memory_m)
    lfilter = _lfilter()
    num = lfilter([1.0], [1.0, -decay], w * a_lp)
    den = lfilter([1.0], [1.0, -decay], w)
    bias = np.where(den > 0.5, num / np.maximum(den, 1e-12), 0.0)
    return np.concatenate([[0.0], bias[:-1]])


@dataclass(frozen=True)
class MatchResult:
    """The tracked database alignment at every grid cell (what was known entering the cell)."""

    offset_m: NDArray[np.float64]  # stored chainage = true + offset
    offset_variance_m2: NDArray[np.float64]
    radius_scale: NDArray[np.float64]  # stored radius = true × scale
    cant_offset_rad: NDArray[np.float64]  # stored cant = true + offset (curves, transitions)
    updates: int  # accepted offset measurements


def _shift_measurement(k_hat: NDArray, k_db_f: NDArray, lo: int, hi: int, pad: int,
                       max_shift: int) -> tuple[float, float, float] | None:
    """(offset, its variance, scale) from the window lo..hi−1 of κ̂ against the filtered
    database ``k_db_f`` (index i + pad ↔ cell i), or None without curvature change in it."""
    y = k_hat[lo:hi]
    shifts = np.arange(-max_shift, max_shift + 1)
    costs = np.empty(shifts.size)
    scales = np.empty(shifts.size)
    yy = float(y @ y)
    for j, d in enumerate(shifts):
        m = k_db_f[lo + pad + d:hi + pad + d]
        mm = float(m @ m)
        c = float(y @ m) / mm if mm > 0 else 0.0
        scales[j] = c
        costs[j] = yy - c * float(y @ m)
    j = int(np.argmin(costs))
    if j in (0, shifts.size - 1) or scales[j] <= 0:
        return None
    c0, c1, c2 = costs[j - 1:j + 2]
    den = c0 - 2 * c1 + c2
    frac = 0.5 * (c0 - c2) / den if den > 0 else 0.0
    m = k_db_f[lo + pad + shifts[j]:hi + pad + shifts[j]]
    slope = np.gradient(m)
    info = float((scales[j] * slope) @ (scales[j] * slope))
    sigma2 = max(float(costs[j]) / max(y.size - 2, 1), 1e-18)
    if info <= 0:
        return None
    return float(shifts[j] + frac), sigma2 / info + 1.0 / 12.0, float(scales[j])


def match_database(profile: OnboardProfile, database, config: TrackMatchConfig
                   ) -> MatchResult:
    """Track the database's chainage offset, radius scale and cant offset along the run."""
    g = config.grid_m
    grid = profile.grid_m
    n = grid.size
    pad = math.ceil(config.max_offset_m / g) + 1
    # the profile's cell k holds cell k − 1's mean: the database read at the same place
    fine = (np.arange(-pad, n + pad) - 0.5) * g
    k_db_f = _lowpass(np.asarray(database.curvature(fine), float), g, config.filter_length_m)
    window = round(config.window_m / g)
    every = max(1, round(config.update_every_m / g))
    max_shift = round(config.max_offset_m / g)
    offset = np.zeros(n)
    var = np.zeros(n)
    d, p = 0.0, config.initial_offset_std_m**2
    updates = 0
    for k in range(n):
        p += config.offset_drift_m2pm * g
        if k >= window and k % every == 0:
            peak = float(np.max(np.abs(k_db_f[k - window + pad:k + pad])))
            if peak >= config.min_curvature_per_m:
                meas = _shift_measurement(profile.curvature_per_m, k_db_f, k - window, k, pad,
                                          max_shift)
                if meas is not None:
                    # overlapping windows: each measurement repeats window/every of the last
                    z, r = meas[0] * g, meas[1] * g * g * (window / every)
                    gain = p / (p + r)
                    d, p = d + gain * (z - d), (1.0 - gain) * p
                    updates += 1
        offset[k], var[k] = d, p
    scale, cant = _scale_and_cant(profile, database, offset, var, config)
    return MatchResult(offset, var, scale, cant, updates)


def _ramp_fraction(t_db: NDArray, config: TrackMatchConfig) -> NDArray:
    """|θ_db| over the largest |θ_db| within ``cant_reach_m``: 1 in a curve body, the ramp's
    fraction in a transition (the database's own knowledge of the route ahead)."""
    from scipy.ndimage import maximum_filter1d  # deferred: scipy.ndimage, ≈ 0.1 s of start-up

    reach = max(1, round(config.cant_reach_m / config.grid_m))
    body = maximum_filter1d(np.abs(t_db), size=2 * reach + 1, mode="nearest")
    return np.where(body > 0, np.abs(t_db) / np.where(body > 0, body, 1.0), 0.0)


def _scale_and_cant(profile: OnboardProfile, database, offset: NDArray, offset_var: NDArray,
                    config: TrackMatchConfig) -> tuple[NDArray, NDArray]:
    """Running radius scale (Σκ̂κ_db/Σκ_db², curves only) and cant offset (mean of
    θ_db − θ̂_c over curves), each known at a cell from the cells before it."""
    g = config.grid_m
    x_db = profile.grid_m - 0.5 * g + offset  # where the profile's cell values were measured
    k_db = _lowpass(np.asarray(database.curvature(x_db), float), g, config.filter_length_m)
    t_db = _lowpass(np.asarray(database.cant_rad(x_db), float), g, config.filter_length_m)
    # curves and their transitions: κ̂ and the database are low-passed alike, so the ramps
    # count too (the first curve's entry is where the database's errors would bite first)
    # (and only once the offset is known: a ramp compared a few metres off biases both)
    w = ((np.abs(k_db) >= config.min_curvature_per_m)
         & (offset_var <= config.aligned_offset_std_m**2)).astype(float)
    num = np.cumsum(w * profile.curvature_per_m * k_db)
    den = np.cumsum(w * k_db * k_db)
    scale = np.where(den > 0, num / np.where(den > 0, den, 1.0), 1.0)
    # least squares of θ_db − θ̂_c = offset × (the ramp fraction of the database cant)
    f = w * _ramp_fraction(np.asarray(database.cant_rad(x_db), float), config)
    csum = np.cumsum(f * np.sign(t_db) * (t_db - profile.cant_rad))
    ff = np.cumsum(f * f)
    cant = np.where(ff > 1.0, csum / np.maximum(ff, 1.0), 0.0)
    prev = (np.concatenate([[1.0], scale[:-1]]), np.concatenate([[0.0], cant[:-1]]))
    return np.clip(prev[0], 0.5, 2.0), prev[1]


class GridTrack:
    """A track profile on a uniform chainage grid, piecewise linear between cell starts, read
    like :class:`rail_adhesion.physics.track.Track` by the estimator and the detector. Cells are
    "straight" where κ and θ_c are below the straight thresholds, else "curve" (``sections``,
    for the auto-zero's zones); positions come from ``geo`` (a track with ``latlon``) or NaN."""

    def __init__(self, grid_m: NDArray, curvature_per_m: NDArray, cant_rad: NDArray,
                 straight: NDArray, geo=None, offset_m: NDArray | None = None,
                 rail_spacing_m: float = 1.5) -> None:
        self.step_m = float(grid_m[1] - grid_m[0]) if grid_m.size > 1 else 1.0
        self.breakpoints_m = np.concatenate([grid_m, [grid_m[-1] + self.step_m]])
        self.length_m = float(self.breakpoints_m[-1])
        self._k = np.asarray(curvature_per_m, float)
        self._t = np.asarray(cant_rad, float)
        k_end = np.concatenate([self._k[1:], self._k[-1:]])
        t_end = np.concatenate([self._t[1:], self._t[-1:]])
        self._dk = (k_end - self._k) / self.step_m
        self._dt = (t_end - self._t) / self.step_m
        # runs of straight or curved cells as sections (the auto-zero's zones, with their
        # margins: calibration.calibration_zones)
        flags = np.asarray(straight, bool)
        starts = np.flatnonzero(np.concatenate([[True], flags[1:] != flags[:-1]]))
        self.section_breakpoints_m = np.concatenate([self.breakpoints_m[starts],
                                                     [self.length_m]])
        self.sections = tuple(SimpleNamespace(kind="straight" if flags[i] else "curve")
                              for i in starts)
        self.geo = geo
        self._offset = offset_m
        self.rail_spacing_m = rail_spacing_m

    def _locate(self, x):
        xa = np.asarray(x, float)
        xc = np.clip(xa, 0.0, self.length_m)
        i = np.clip(np.searchsorted(self.breakpoints_m[1:-1], xc, side="right"), 0,
                    self._k.size - 1)
        inside = (xa >= 0.0) & (xa <= self.length_m)
        return i, xc - self.breakpoints_m[i], inside, xa.ndim == 0

    @staticmethod
    def _out(v, scalar: bool):
        return float(v) if scalar else v

    def curvature(self, x):
        i, d, _, scalar = self._locate(x)
        return self._out(self._k[i] + self._dk[i] * d, scalar)

    def cant_rad(self, x):
        i, d, _, scalar = self._locate(x)
        return self._out(self._t[i] + self._dt[i] * d, scalar)

    def curvature_gradient(self, x):
        i, _, inside, scalar = self._locate(x)
        return self._out(np.where(inside, self._dk[i], 0.0), scalar)

    def cant_gradient(self, x):
        i, _, inside, scalar = self._locate(x)
        return self._out(np.where(inside, self._dt[i], 0.0), scalar)

    def cant_deficiency_mps2(self, x, speed_mps: float, gravity_mps2: float = 9.81):
        return speed_mps**2 * self.curvature(x) - gravity_mps2 * self.cant_rad(x)

    def latlon(self, x, *args, **kwargs):
        if self.geo is None:
            nan = np.full(np.shape(x), np.nan)
            return (float(nan), float(nan)) if np.ndim(x) == 0 else (nan, nan)
        shift = 0.0
        if self._offset is not None:
            i, _, _, _ = self._locate(x)
            shift = self._offset[i]
        return self.geo.latlon(np.asarray(x, float) + shift, *args, **kwargs)

    def heading_deg(self, x):
        if self.geo is None:
            return self._out(np.full(np.shape(x), np.nan), np.ndim(x) == 0)
        return self.geo.heading_deg(x)


def _slewed(target: NDArray, max_step: float) -> NDArray:
    """``target`` followed with steps of at most ``max_step`` per cell."""
    out = np.empty_like(target)
    d = 0.0
    for k, t in enumerate(target.tolist()):
        d += min(max(t - d, -max_step), max_step)
        out[k] = d
    return out


def grid_track(source: str, profile: OnboardProfile, database, config: TrackMatchConfig
               ) -> tuple[GridTrack, MatchResult | None]:
    """The track the estimator and the detector use for ``source`` "matched" (the database
    aligned) or "on_board" (the profile alone, positions unknown)."""
    if source == "on_board":
        straight = np.abs(profile.curvature_per_m) < config.straight_curvature_per_m
        return GridTrack(profile.grid_m, profile.curvature_per_m, profile.cant_rad,
                         straight), None
    if source != "matched":
        raise ValueError(f"source must be one of {SOURCES[1:]} (got {source!r})")
    match = match_database(profile, database, config)
    # the offset in use follows the tracked one at a bounded rate: a step would put a step
    # into κ, a spike into dκ/dx and so into the yaw-moment input I_w d(Vκ)/dt
    x_db = profile.grid_m + _slewed(match.offset_m, config.offset_slew * config.grid_m)
    k_db = np.asarray(database.curvature(x_db), float)
    t_db = np.asarray(database.cant_rad(x_db), float)
    kappa = k_db * match.radius_scale
    # the offset is on a curve's cant; its ramps carry it in proportion (a ramp's fraction:
    # |θ_db| over the largest |θ_db| within reach of a transition, database knowledge)
    theta = np.sign(t_db) * np.maximum(
        np.abs(t_db) - match.cant_offset_rad * _ramp_fraction(t_db, config), 0.0)
    straight = (k_db == 0.0) & (t_db == 0.0)
    return GridTrack(profile.grid_m, kappa, theta, straight, geo=database,
                     offset_m=x_db - profile.grid_m,
                     rail_spacing_m=float(getattr(database, "rail_spacing_m", 1.5))), match
