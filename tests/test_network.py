"""rail-adhesion map: events of many runs merged into sites (docs/network.md).

The runs are written as bags whose true sites are known by construction (positions and events
only, so that two dozen runs take a second), plus one run through the offline engine. The
outputs are read back with independent tools: the GeoJSON against RFC 7946's rules, the
GeoPackage with GDAL (pyogrio), the page in a headless chromium.
"""

from __future__ import annotations

import csv
import json
import math
import shutil
import struct
import subprocess
from pathlib import Path

import pytest
import yaml

from rail_adhesion.cli.main import main
from rail_adhesion.io import topics
from rail_adhesion.io.bag import BagWriter, message_class

LAT0, LON0 = 52.765, -1.23
EARTH_R_M = 6_371_000.0
SPEED_MPS = 30.0
ROUTE_M = 1500.0
DAY_NS = 86_400 * 1_000_000_000
N_RUNS = 22
# true sites (start, end, condition code) and the runs (by index) that detect each
SITES = [(300.0, 380.0, 2), (700.0, 760.0, 3), (1000.0, 1100.0, 2)]
SEEN_BY = [set(range(N_RUNS)), set(range(0, N_RUNS, 2)), set(range(N_RUNS - 5, N_RUNS))]
FALSE_ALARM = (5, 500.0, 510.0)  # run 5 alone reports 500-510 m
CONFIDENCE = 0.8
SIGMA_M = 1.0  # reported chainage standard deviation


def lon_of(x_m: float) -> float:
    """A route due east from (LAT0, LON0): longitude at chainage x (small-distance formula)."""
    return LON0 + math.degrees(x_m / (EARTH_R_M * math.cos(math.radians(LAT0))))


def _event(cls, t_ns, event_id, status, condition, x0, x1):
    m = cls()
    m.header.stamp.sec, m.header.stamp.nanosec = divmod(t_ns, 1_000_000_000)
    m.header.frame_id = "map"
    m.event_id, m.status, m.condition = event_id, status, condition
    m.start_chainage_m, m.end_chainage_m = x0, x1
    m.latitude_deg, m.longitude_deg = LAT0, lon_of(x0)
    m.end_latitude_deg, m.end_longitude_deg = LAT0, lon_of(x1)
    m.confidence, m.min_slope_ratio = CONFIDENCE, math.nan
    return m


def _run_events(k: int) -> list[tuple[float, float, int]]:
    """Run k's detections: the true sites it sees, a few metres off (its own position error)."""
    shift = ((k * 7) % 9) - 4.0
    out = [(x0 + shift, x1 + shift * 0.5, c)
           for (x0, x1, c), seen in zip(SITES, SEEN_BY, strict=True) if k in seen]
    if k == FALSE_ALARM[0]:
        out.append((FALSE_ALARM[1], FALSE_ALARM[2], 2))
    return sorted(out)


def write_run(directory: Path, k: int) -> Path:
    """A bag of run k: /train/position at 10 Hz over the route, its events, its scenario."""
    position_cls = message_class(topics.POSITION.type_name)
    event_cls = message_class(topics.ADHESION_EVENTS.type_name)
    t0 = k * DAY_NS  # one run a day
    bag = directory / f"run{k:02d}"
    scenario = {"name": f"synthetic_{k:02d}", "track": {
        "geo_origin": {"lat_deg": LAT0, "lon_deg": LON0, "heading_deg": 90.0},
        "sections": [{"kind": "straight", "length_m": ROUTE_M}]}}
    events = _run_events(k)
    with BagWriter(bag) as w:
        w.add_topic(topics.POSITION)
        w.add_topic(topics.ADHESION_EVENTS)
        w.add_run_info({"scenario_name": scenario["name"],
                        "file:scenario.yaml": yaml.safe_dump(scenario)})
        pending = [(x1 + 20.0, i, x0, x1, c) for i, (x0, x1, c) in enumerate(events, 1)]
        for j in range(int(ROUTE_M / SPEED_MPS * 10) + 1):
            x = j * SPEED_MPS / 10
            t = t0 + j * 100_000_000
            m = position_cls()
            m.header.stamp.sec, m.header.stamp.nanosec = divmod(t, 1_000_000_000)
            m.header.frame_id = "map"
            m.chainage_m, m.speed_mps, m.latitude_deg, m.longitude_deg = x, SPEED_MPS, LAT0, \
                lon_of(x)
            m.chainage_variance_m2 = SIGMA_M ** 2
            w.write_message(topics.POSITION.name, t, m)
            for due, i, x0, x1, c in [p for p in pending if p[0] <= x]:
                # opened with a shorter extent, closed with the final one
                w.write_message(topics.ADHESION_EVENTS.name, t,
                                _event(event_cls, t, i, 0, c, x0, x0 + 5.0))
                w.write_message(topics.ADHESION_EVENTS.name, t + 1,
                                _event(event_cls, t + 1, i, 2, c, x0, x1))
                pending.remove((due, i, x0, x1, c))
    return bag


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> list[Path]:
    directory = tmp_path_factory.mktemp("runs")
    return [write_run(directory, k) for k in range(N_RUNS)]


def read_csv(path: Path) -> list[dict]:
    with open(path) as f:
        return list(csv.DictReader(f))


def test_map_gives_one_site_per_true_site_with_its_counts(runs, tmp_path):
    assert main(["map", *map(str, runs), "--out", str(tmp_path)]) == 0
    rows = sorted(read_csv(tmp_path / "sites.csv"), key=lambda r: float(r["start_chainage_m"]))
    assert len(rows) == len(SITES) + 1  # the false alarm stays a site of its own
    true_rows = [r for r in rows if float(r["start_chainage_m"]) != FALSE_ALARM[1]]
    for row, (x0, x1, c), seen in zip(true_rows, SITES, SEEN_BY, strict=True):
        assert abs(float(row["start_chainage_m"]) - x0) <= 4.0
        assert abs(float(row["end_chainage_m"]) - x1) <= 2.0
        assert int(row["runs_seen"]) == len(seen)
        assert int(row["runs_passed"]) == N_RUNS - len(seen)  # every run covers the route
        assert row["condition"] == {2: "low", 3: "very_low"}[c]
    alarm = next(r for r in rows if float(r["start_chainage_m"]) == FALSE_ALARM[1])
    assert (int(alarm["runs_seen"]), int(alarm["runs_passed"])) == (1, N_RUNS - 1)
    assert float(alarm["confidence"]) < 0.1 < float(true_rows[0]["confidence"])
    for name in ("sites.geojson", "map.html", "map.png"):
        assert (tmp_path / name).stat().st_size > 0
    assert (tmp_path / "map.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_confidence_combines_detections_and_decays(runs, tmp_path):
    """docs/network.md §3 by hand for the site seen by the last five runs (days 17-21)."""
    assert main(["map", *map(str, runs), "--out", str(tmp_path)]) == 0
    row = max(read_csv(tmp_path / "sites.csv"), key=lambda r: float(r["start_chainage_m"]))
    newest_day = N_RUNS - 1
    # run k's stamps lie within a minute of day k (below the CSV's 4 decimals at a 30-day
    # half-life): weight 0.5 ** (age in days / 30) for each detection and each pass
    w_seen = [0.5 ** ((newest_day - k) / 30.0) for k in sorted(SEEN_BY[2])]
    w_passed = [0.5 ** ((newest_day - k) / 30.0) for k in range(N_RUNS) if k not in SEEN_BY[2]]
    expected = (1 - math.prod(1 - CONFIDENCE * w for w in w_seen)) * sum(w_seen) / (
        sum(w_seen) + sum(w_passed))
    assert float(row["confidence"]) == pytest.approx(expected, abs=2e-4)  # CSV: 4 decimals


def _no_nan(text: str):
    raise AssertionError(f"{text} is not JSON (RFC 8259)")


def test_geojson_follows_rfc7946(runs, tmp_path):
    assert main(["map", *map(str, runs), "--out", str(tmp_path)]) == 0
    doc = json.loads((tmp_path / "sites.geojson").read_text(), parse_constant=_no_nan)
    assert doc["type"] == "FeatureCollection" and "crs" not in doc  # RFC 7946 section 4
    assert len(doc["features"]) == len(SITES) + 1
    for f in doc["features"]:
        assert f["type"] == "Feature" and isinstance(f["properties"], dict)
        assert set(f["properties"]) >= {"site_id", "condition", "confidence", "runs_seen",
                                        "runs_passed", "first_seen", "last_seen",
                                        "start_chainage_m", "end_chainage_m"}
        g = f["geometry"]
        assert g["type"] == "LineString" and len(g["coordinates"]) >= 2  # RFC 7946 section 3.1.4
        for position in g["coordinates"]:
            lon, lat = position  # RFC 7946 section 3.1.1: longitude first; no altitude here
            assert -180 <= lon <= 180 and -90 <= lat <= 90
            assert abs(lon - LON0) < 0.05 and abs(lat - LAT0) < 1e-6
        p = f["properties"]
        lons = [c[0] for c in g["coordinates"]]
        assert min(lons) == pytest.approx(lon_of(p["start_chainage_m"]), abs=2e-7)
        assert max(lons) == pytest.approx(lon_of(p["end_chainage_m"]), abs=2e-7)


def _wkb_linestring(wkb: bytes) -> list[tuple[float, float]]:
    order = "<" if wkb[0] == 1 else ">"
    kind, n = struct.unpack_from(order + "II", wkb, 1)
    assert kind == 2
    v = struct.unpack_from(order + f"{2 * n}d", wkb, 9)
    return list(zip(v[0::2], v[1::2], strict=True))


def read_gpkg(path: Path, layer: str):
    """A layer through GDAL: (meta, geometries as point lists, {field: values})."""
    from pyogrio.raw import read

    meta, _fids, geometry, fields = read(path, layer=layer)
    columns = {name: list(values) for name, values in zip(meta["fields"], fields, strict=True)}
    return meta, [None if g is None else _wkb_linestring(g) for g in geometry], columns


def test_geopackage_opens_in_gdal(runs, tmp_path):
    import pyogrio

    db = tmp_path / "sites.gpkg"
    assert main(["map", *map(str, runs), "--out", str(tmp_path / "out"), "--db", str(db)]) == 0
    layers = {name: kind for name, kind in pyogrio.list_layers(db)}
    assert layers["sites"] == "LineString" and layers["runs"] == "LineString"
    meta, geoms, cols = read_gpkg(db, "sites")
    assert meta["crs"] == "EPSG:4326" and meta["geometry_type"] == "LineString"
    assert len(geoms) == len(SITES) + 1
    assert sorted(cols["runs_seen"]) == sorted([len(s) for s in SEEN_BY] + [1])
    for g, x0, x1 in zip(geoms, cols["start_chainage_m"], cols["end_chainage_m"], strict=True):
        assert g[0][0] == pytest.approx(lon_of(x0), abs=1e-9) and g[0][1] == pytest.approx(LAT0)
        assert g[-1][0] == pytest.approx(lon_of(x1), abs=1e-9)
    meta, geoms, cols = read_gpkg(db, "runs")
    assert len(cols["run_id"]) == N_RUNS and len(set(cols["run_id"])) == N_RUNS
    assert all(g[0][0] == pytest.approx(LON0) for g in geoms)


def test_three_batches_and_repeats_give_the_same_sites_as_one_batch(runs, tmp_path):
    one, three = tmp_path / "one.gpkg", tmp_path / "three.gpkg"
    assert main(["map", *map(str, runs), "--out", str(tmp_path / "a"), "--db", str(one)]) == 0
    batches = [runs[:7], runs[7:15], runs[15:]]
    for i, batch in enumerate(batches):
        assert main(["map", *map(str, batch), "--out", str(tmp_path / f"b{i}"),
                     "--db", str(three)]) == 0
    copy = tmp_path / "copy_of_run3"
    shutil.copytree(runs[3], copy)
    assert main(["map", str(runs[0]), str(copy), "--out", str(tmp_path / "c"),
                 "--db", str(three)]) == 0  # a run added again, and a copy: nothing changes
    _, g1, c1 = read_gpkg(one, "sites")
    _, g3, c3 = read_gpkg(three, "sites")
    assert c1 == c3 and g1 == g3
    assert len(read_gpkg(three, "runs")[2]["run_id"]) == N_RUNS
    # the outputs drawn from the store alone are those of the last batch
    assert main(["map", "--out", str(tmp_path / "d"), "--db", str(three)]) == 0
    assert (tmp_path / "d" / "sites.geojson").read_text() == \
        (tmp_path / "c" / "sites.geojson").read_text()


def _chromium() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.mark.skipif(_chromium() is None, reason="chromium missing: scripts/setup.sh installs it")
def test_map_page_loads_in_a_browser_without_errors(runs, tmp_path):
    assert main(["map", *map(str, runs), "--out", str(tmp_path)]) == 0
    page = tmp_path / "map.html"
    result = subprocess.run(
        [_chromium(), "--headless", "--disable-gpu", "--no-sandbox", "--no-first-run",
         f"--user-data-dir={tmp_path / 'profile'}", "--enable-logging=stderr", "--v=0",
         "--virtual-time-budget=5000", "--dump-dom", page.as_uri()],
        capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr[-2000:]
    dom = result.stdout
    site_ids = [r["site_id"] for r in read_csv(tmp_path / "sites.csv")]
    assert f'data-sites-drawn="{len(site_ids)}"' in dom  # the script ran to its end
    for site_id in site_ids:
        assert dom.count(f'data-site-id="{site_id}"') == 2  # its line and its table row
    console = [line for line in result.stderr.splitlines() if "CONSOLE" in line
               or "Uncaught" in line]
    assert not console, console


def test_bad_input_is_one_line_and_exit_2(runs, tmp_path, capsys):
    assert main(["map", str(tmp_path / "missing"), "--out", str(tmp_path / "o")]) == 2
    not_gpkg = tmp_path / "x.gpkg"
    not_gpkg.write_text("not a database")
    assert main(["map", str(runs[0]), "--out", str(tmp_path / "o"), "--db", str(not_gpkg)]) == 2
    assert main(["map", str(runs[0]), "--out", str(tmp_path / "o"), "--merge-m", "-1"]) == 2
    assert main(["map", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 4 and all(line.startswith("rail-adhesion map:") for line in err)
