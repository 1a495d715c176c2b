"""The train's position from the odometry and the fixes (docs/estimator.md §7.14), against
independent values: the least-squares closed form of a straight-line fit, the geometry of a
point set off the centre line, the chord of an arc, and the odometry itself without fixes."""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest

from rail_adhesion.config import ConfigError, default_config_dir, load_yaml
from rail_adhesion.detection.outputs import AdhesionEvent, AdhesionState
from rail_adhesion.estimation.positioning import (
    ChordDistance,
    FixProjector,
    PositionFilter,
    PositioningConfig,
    TrainPosition,
    load_positioning_config,
)
from rail_adhesion.physics.track import GeoOrigin, Section, Track
from rail_adhesion.pipeline.positioning import HeldOutputs, place_outputs

# q = 0 and a prior far wider than the data: the filter is the least-squares fit
DIFFUSE = PositioningConfig(initial_offset_std_m=1.0e4, initial_scale_std=0.2,
                            offset_drift_m2_per_m=0.0, scale_drift_per_m=0.0, gate_sigma=1.0e3)


def _route() -> Track:
    return Track([Section("straight", 400.0),
                  Section("transition", 100.0),
                  Section("curve", 600.0, radius_m=800.0, cant_mm=100.0, direction="left"),
                  Section("transition", 100.0), Section("straight", 800.0)],
                 geo_origin=GeoOrigin(52.765, -1.23, 63.0))


def test_scale_and_offset_converge_to_the_truth_within_the_least_squares_std():
    """Odometry s = (x − b)(1 + e) for the true x, fixes z = x + N(0, σ²): the filter's ĉ is
    1/(1 + e) and b̂ is b, each within 3 of its own σ, and that σ is the closed form of the
    straight-line fit, var(ĉ) = σ²/Σ(s − s̄)², var(b̂ + ĉ s̄) = σ²/n."""
    rng = np.random.default_rng(7)
    e, b, sigma = 0.012, 3.0, 4.0
    x = np.linspace(0.0, 2000.0, 401)
    s = (x - b) * (1.0 + e)
    f = PositionFilter(DIFFUSE)
    for sk, zk in zip(s, x + sigma * rng.standard_normal(x.size), strict=True):
        assert f.update(float(sk), float(zk), sigma)
    sxx = float(np.sum((s - s.mean()) ** 2))
    std_c = sigma / math.sqrt(sxx)
    assert math.sqrt(f.P[1, 1]) == pytest.approx(std_c, rel=1e-3)
    assert f.position_variance(float(s.mean())) == pytest.approx(sigma**2 / x.size, rel=1e-3)
    assert abs(f.x[1] - 1.0 / (1.0 + e)) < 3.0 * std_c
    std_b = math.sqrt(f.P[0, 0])
    assert abs(f.x[0] - b) < 3.0 * std_b
    # the corrected position at the route's end against the odometry's 24 m
    assert abs(f.position(float(s[-1])) - x[-1]) < 3.0 * math.sqrt(f.position_variance(s[-1]))
    assert abs(s[-1] - x[-1]) > 20.0


def test_process_noise_lets_the_position_follow_a_drift():
    """A scale error that steps from 1.0 % to 0.5 % half way along 20 km: with the packaged
    random walks the position at the end is within 3 of its stated σ (and 3 m) of the truth;
    a filter without them (one straight line through a bent one) is more than 10 m out."""
    rng = np.random.default_rng(3)
    x = np.linspace(0.0, 20000.0, 4001)
    e = np.where(x < 10000.0, 0.010, 0.005)
    s = np.concatenate([[0.0], np.cumsum(np.diff(x) * (1.0 + e[1:]))])
    z = x + 4.0 * rng.standard_normal(x.size)
    packaged = PositionFilter(load_positioning_config())
    still = PositionFilter(dataclasses.replace(load_positioning_config(), scale_drift_per_m=0.0,
                                               offset_drift_m2_per_m=0.0, gate_sigma=1.0e3))
    for sk, zk in zip(s.tolist(), z.tolist(), strict=True):
        packaged.update(sk, zk, 4.0)
        still.update(sk, zk, 4.0)
    end = float(s[-1])
    err = abs(packaged.position(end) - x[-1])
    assert err < min(3.0, 3.0 * math.sqrt(packaged.position_variance(end)))
    assert abs(still.position(end) - x[-1]) > 10.0


def test_a_fix_beside_the_line_projects_on_its_chainage():
    """A point set 3 m off the centre line, square to its heading, lies at that chainage."""
    track = _route()
    proj = FixProjector(track, load_positioning_config())
    for x in (50.0, 450.0, 812.3, 1290.0, 1700.0):
        chi = math.radians(track.heading_deg(x))
        lat, lon = track.latlon(x, 3.0 * math.cos(chi), -3.0 * math.sin(chi))
        assert proj.chainage(lat, lon, x + 40.0) == pytest.approx(x, abs=0.02)
    # a point 100 m off the line is not on it
    lat, lon = track.latlon(450.0, 100.0, 0.0)
    assert proj.chainage(lat, lon, 450.0) is None


def test_chained_fixes_on_a_curve_fall_short_of_the_arc_by_the_chord_formula():
    """Noise-free fixes every metre on a 1000 m arc of R = 800 m, chained every L = 200 m:
    five chords, each L³/(24 R²) shorter than its arc (to first order)."""
    radius, length = 800.0, 1000.0
    track = Track([Section("curve", length, radius_m=radius, cant_mm=0.0, direction="right")],
                  geo_origin=GeoOrigin(52.0, 0.0, 10.0))
    cfg = dataclasses.replace(load_positioning_config(), fix_noise_m=1.0e-9)
    chords = ChordDistance(cfg)
    out = None
    for x in np.arange(0.0, length + 0.5, 1.0):
        lat, lon = track.latlon(float(x))
        z = chords.chainage(lat, lon, float(x))
        out = z if z is not None else out
    chord_m = cfg.chord_m
    expected = length - 5 * chord_m**3 / (24.0 * radius**2)
    assert out == pytest.approx(expected, abs=0.02)


def test_without_fixes_the_position_is_the_odometrys():
    pos = TrainPosition(load_positioning_config(), _route())
    assert pos.chainage(123.456, 10.0) == 123.456
    for k in range(100):  # readings without a fix (no geographic position)
        pos.add_fix(k * 10_000_000, 0.25 * k, math.nan, math.nan)
    assert pos.state_at(1.0) is None
    assert pos.chainage(123.456, 10.0) == 123.456
    assert math.isnan(pos.std_m(123.456, 10.0))
    off = TrainPosition(dataclasses.replace(load_positioning_config(), enabled=False), _route())
    lat, lon = _route().latlon(10.0)
    off.add_fix(0, 9.0, lat, lon)
    assert off.chainage(9.0, 1.0) == 9.0


def _state(t_s: float, x: float) -> AdhesionState:
    return AdhesionState(t_s, "track", x, x - 20.0, 0, (1.0, 0.0, 0.0, 0.0), True, 1e-6,
                         math.nan, math.nan, 0.5, False)


def test_an_output_waits_for_the_fixes_up_to_its_stamp_and_is_placed_by_them():
    """Fixes of a train whose odometry reads 2 % long: an output is held until a reading at
    or after its stamp is in, then placed with the filter's state at that stamp, the same
    numbers as placing it after the whole run (the offline engine's order)."""
    track = _route()
    cfg = load_positioning_config()
    held, later = HeldOutputs(TrainPosition(cfg, track)), TrainPosition(cfg, track)
    rng = np.random.default_rng(1)
    outputs, placed = [], []
    for k in range(600):  # 60 s at 25 m/s, readings at 10 Hz
        t_ns, x = k * 100_000_000, 2.5 * k
        lat, lon = track.latlon(x, *(3.0 * rng.standard_normal(2)))
        if k % 50 == 49:  # an output of this stamp, ahead of this stamp's reading
            out = _state(t_ns * 1e-9, 1.02 * x)
            outputs.append(out)
            assert held.add([out]) == []
            assert len(held) == 1
        held.position.add_fix(t_ns, 1.02 * x, lat, lon)
        later.add_fix(t_ns, 1.02 * x, lat, lon)
        placed += held.release()
        assert len(held) == 0
    assert [o.chainage_m for o in placed] == [o.chainage_m
                                              for o in place_outputs(outputs, later)]
    assert len(placed) == 12
    assert abs(placed[-1].chainage_m - 2.5 * 599) < 3.0  # the odometry's is 30 m long


def test_event_latitude_longitude_follow_the_placed_chainage():
    track = _route()
    pos = TrainPosition(load_positioning_config(), track)
    for k in range(300):
        x = 2.5 * k
        lat, lon = track.latlon(x)
        pos.add_fix(k * 100_000_000, 0.99 * x, lat, lon)
    ev = AdhesionEvent(29.9, "map", 1, 0, 2, 0.99 * 600.0, 0.99 * 700.0, 0.0, 0.0, 0.0, 0.0,
                       0.9, math.nan)
    (out,) = place_outputs([ev], pos)
    assert out.start_chainage_m == pytest.approx(600.0, abs=0.5)
    assert out.end_chainage_m == pytest.approx(700.0, abs=0.5)
    lat, lon = track.latlon(out.start_chainage_m)
    assert (out.latitude_deg, out.longitude_deg) == (pytest.approx(lat), pytest.approx(lon))


def test_a_bad_value_names_its_key(tmp_path):
    data = load_yaml(default_config_dir() / "positioning.yaml")
    data["positioning"]["fix_rate_hz"] = -1.0
    path = tmp_path / "positioning.yaml"
    import yaml

    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match=r"positioning\.fix_rate_hz"):
        load_positioning_config(path)


def test_readings_fed_in_bulk_are_taken_as_one_by_one():
    """add_fixes (a run's readings at once) against add_fix reading by reading: jittered
    stamps at 500 Hz, fixes missing (NaN) for a stretch, the batches split at arbitrary
    readings (mid receiver period too): the same fixes reach the filter, the same states."""
    track = _route()
    cfg = load_positioning_config()
    rng = np.random.default_rng(7)
    n = 6000
    t_ns = np.cumsum(rng.integers(1_500_000, 2_500_000, n)).astype(np.int64)
    x = np.cumsum(np.full(n, 0.05))
    lat, lon = track.latlon(x, *(3.0 * rng.standard_normal((2, n))))
    lat[2000:2600] = math.nan
    one, bulk = TrainPosition(cfg, track), TrainPosition(cfg, track)
    for k in range(n):
        one.add_fix(int(t_ns[k]), 1.01 * x[k], lat[k], lon[k])
    cuts = [0, 1, 37, 1000, 1001, 2300, 4999, n]
    for lo, hi in itertools.pairwise(cuts):
        bulk.add_fixes(t_ns[lo:hi], 1.01 * x[lo:hi], lat[lo:hi], lon[lo:hi])
    assert one.filter.accepted > 100
    assert list(bulk._times) == list(one._times)
    assert list(bulk._states) == list(one._states)
    assert bulk.fix_time_ns == one.fix_time_ns == int(t_ns[-1])


class _EastAxisPlan:
    """A database whose centre line is the east axis (nodes every 0.25 m) and whose fixes'
    (latitude, longitude) are their plan (north, east) in metres: a fix lands exactly where
    a test puts it, at a threshold if need be."""

    geo_origin = GeoOrigin(0.0, 0.0, 90.0)

    def __init__(self, length_m: float) -> None:
        self._grid = np.arange(0.0, length_m + 0.125, 0.25)

    def plan_nodes(self):
        return self._grid, self._grid.copy(), np.zeros_like(self._grid)

    def en_of_latlon(self, lat_deg, lon_deg):
        return lon_deg, lat_deg


def _period_edge_readings(rng, n: int, period_ns: int):
    """Stamps at receiver-period edges (on one, a nanosecond before and after it), several
    readings in one period and periods without one; the GNSS out for a stretch, one reading
    without odometry."""
    edges = np.sort(rng.choice(n, n // 3, replace=False))
    t_ns = np.cumsum(rng.integers(1_000_000, 40_000_000, n)).astype(np.int64)
    t_ns[edges] = (t_ns[edges] // period_ns) * period_ns + rng.integers(-1, 2, edges.size)
    t_ns = np.maximum.accumulate(t_ns)
    x = 0.5 + np.cumsum(20.0e-9 * np.diff(t_ns, prepend=0))  # 20 m/s
    odometry = 1.012 * x - 2.0
    odometry[n // 2] = math.nan
    return t_ns, x, odometry


@pytest.mark.parametrize("database", ["plan", "none"])
def test_fixes_in_bulk_at_period_edges_gaps_and_thresholds_are_taken_as_one_by_one(
        database, monkeypatch):
    """add_fixes against add_fix reading by reading, the compiled loop's edges: readings on
    the receiver periods' edges, a GNSS gap, fixes gated out and beyond the lateral limit, a
    short history (states dropped as they go), batches cut at period edges and within
    periods, the first readings fed one by one; with a database one fix exactly at the
    lateral limit and one exactly at the gate, which the loop hands to the reference (the
    filter has no reset). Without one, the fixes chained."""
    cfg = dataclasses.replace(load_positioning_config(), history_s=30.0)
    period = round(1e9 / cfg.fix_rate_hz)
    rng = np.random.default_rng(11)
    n = 4000
    t_ns, x, odometry = _period_edge_readings(rng, n, period)
    north = 3.0 * rng.standard_normal(n)
    east = x + 3.0 * rng.standard_normal(n)
    east[rng.random(n) < 0.03] += 80.0  # multipath: gated out
    north[rng.random(n) < 0.03] += 45.0  # off this line: beyond the lateral limit
    north[1200:1500] = math.nan  # the GNSS out
    plan = _EastAxisPlan(float(x[-1]) + 500.0)
    if database == "none":  # chained fixes on the route's plane
        track = _route()
        lat, lon = track.latlon(x, east - x, north)
    else:
        lat, lon = north, east
        first = np.flatnonzero(np.diff(t_ns // period, prepend=-1))
        at_limit, at_gate = first[300], first[500]
        lat[at_limit] = cfg.max_lateral_m
        lon[at_gate] = _at_the_gate(cfg, plan, t_ns, odometry, lat, lon, at_gate)
    one, bulk = (TrainPosition(cfg, plan if database == "plan" else None) for _ in range(2))
    for k in range(n):
        one.add_fix(int(t_ns[k]), float(odometry[k]), float(lat[k]), float(lon[k]))
    handed_back = []
    use_fix = TrainPosition._use_fix
    monkeypatch.setattr(TrainPosition, "_use_fix",
                        lambda self, *a: handed_back.append(a) or use_fix(self, *a))
    for k in range(5):
        bulk.add_fix(int(t_ns[k]), float(odometry[k]), float(lat[k]), float(lon[k]))
    handed_back.clear()
    edges = np.flatnonzero(np.diff(t_ns // period))[[10, 300, 301]] + 1
    cuts = sorted({5, 6, 997, 2500, *edges.tolist(), n})
    for lo, hi in itertools.pairwise(cuts):
        bulk.add_fixes(t_ns[lo:hi], odometry[lo:hi], lat[lo:hi], lon[lo:hi])

    assert one.filter.accepted > 200 and one.filter.rejected > 5
    assert len(one._times) < one.filter.accepted  # the history dropped its oldest states
    assert list(bulk._times) == list(one._times)
    assert list(bulk._states) == list(one._states)
    assert bulk.filter.packed().tolist() == one.filter.packed().tolist()
    assert (bulk._next_ns, bulk.fix_time_ns) == (one._next_ns, one.fix_time_ns)
    assert len(handed_back) == (2 if database == "plan" else 0)


def _at_the_gate(cfg, plan, t_ns, odometry, lat, lon, k: int) -> float:
    """The east [m] that puts fix ``k`` at the filter's gate: innovation² = gate² · S to
    within rounding, from the filter's state over the readings before it (its predict step
    written out here)."""
    before = TrainPosition(cfg, plan)
    for j in range(k):
        before.add_fix(int(t_ns[j]), float(odometry[j]), float(lat[j]), float(lon[j]))
    f, s = before.filter, float(odometry[k])
    p = f.P + np.diag([cfg.offset_drift_m2_per_m, cfg.scale_drift_per_m]) * abs(s - f._s_last)
    h = np.array([1.0, s])
    return float(h @ f.x) + cfg.gate_sigma * math.sqrt(float(h @ p @ h) + cfg.fix_noise_m**2)
