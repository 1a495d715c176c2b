"""The site store: an OGC GeoPackage (SQLite) written with the standard library.

Layers (docs/network.md §4): ``sites`` and ``runs`` (features, WGS 84 LineStrings), and two
attribute tables, ``detections`` (every run's final events) and ``track_points`` (every run's
track), from which the sites are merged again whenever runs are added — a store never needs the
bags it was filled from. Runs are keyed by their id (:func:`rail_adhesion.network.runs.run_id_of`),
so adding a run twice changes nothing.

Geometries are GeoPackage binary: the "GP" header (version 0, little-endian, an x/y envelope,
the SRS id) followed by ISO WKB (a LineString: byte order, type 2, point count, x/y doubles).
"""

from __future__ import annotations

import datetime
import math
import sqlite3
import struct
from collections.abc import Iterable, Sequence
from pathlib import Path

from rail_adhesion.network.runs import Detection, RunRecord
from rail_adhesion.network.sites import Site

APPLICATION_ID = 0x47504B47  # "GPKG"
USER_VERSION = 10400  # GeoPackage 1.4.0
WGS84 = 4326
_WGS84_WKT = ('GEOGCS["WGS 84",DATUM["WGS_1984",SPHEROID["WGS 84",6378137,298.257223563,'
              'AUTHORITY["EPSG","7030"]],AUTHORITY["EPSG","6326"]],PRIMEM["Greenwich",0,'
              'AUTHORITY["EPSG","8901"]],UNIT["degree",0.0174532925199433,'
              'AUTHORITY["EPSG","9122"]],AUTHORITY["EPSG","4326"]]')


class StoreError(ValueError):
    """A site store that cannot be used (not a GeoPackage, or not one of ours)."""


def linestring_blob(points: Sequence[tuple[float, float]], srs_id: int = WGS84) -> bytes | None:
    """GeoPackage binary geometry of a LineString of (x, y) = (longitude, latitude); None
    (SQL NULL) for fewer than two points."""
    if len(points) < 2:
        return None
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    flags = 0b0000_0011  # envelope type 1 (min/max x, y), little-endian
    header = b"GP" + struct.pack("<BBi4d", 0, flags, srs_id, min(xs), max(xs), min(ys), max(ys))
    wkb = struct.pack("<BII", 1, 2, len(points)) + b"".join(
        struct.pack("<2d", x, y) for x, y in points)
    return header + wkb


def linestring_points(blob: bytes | None) -> tuple[tuple[float, float], ...]:
    """The points of a :func:`linestring_blob` (any envelope type, either byte order)."""
    if blob is None:
        return ()
    if blob[:2] != b"GP":
        raise StoreError("geometry without the GeoPackage binary header")
    flags = blob[3]
    envelope_doubles = {0: 0, 1: 4, 2: 6, 3: 6, 4: 8}[(flags >> 1) & 0b111]
    at = 8 + 8 * envelope_doubles
    order = "<" if blob[at] == 1 else ">"
    kind, n = struct.unpack_from(order + "II", blob, at + 1)
    if kind != 2:
        raise StoreError(f"geometry type {kind} is not a LineString")
    values = struct.unpack_from(order + f"{2 * n}d", blob, at + 9)
    return tuple(zip(values[0::2], values[1::2], strict=True))


def iso_utc(t_ns: int) -> str:
    """A stamp as the GeoPackage DATETIME text (ISO 8601, UTC, milliseconds)."""
    t = datetime.datetime.fromtimestamp(t_ns / 1e9, tz=datetime.UTC)
    return t.strftime("%Y-%m-%dT%H:%M:%S.") + f"{t.microsecond // 1000:03d}Z"


_CORE = """
CREATE TABLE gpkg_spatial_ref_sys (
  srs_name TEXT NOT NULL, srs_id INTEGER PRIMARY KEY, organization TEXT NOT NULL,
  organization_coordsys_id INTEGER NOT NULL, definition TEXT NOT NULL, description TEXT);
CREATE TABLE gpkg_contents (
  table_name TEXT NOT NULL PRIMARY KEY, data_type TEXT NOT NULL, identifier TEXT UNIQUE,
  description TEXT DEFAULT '',
  last_change DATETIME NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now')),
  min_x DOUBLE, min_y DOUBLE, max_x DOUBLE, max_y DOUBLE, srs_id INTEGER,
  CONSTRAINT fk_gc_r_srs_id FOREIGN KEY (srs_id) REFERENCES gpkg_spatial_ref_sys(srs_id));
CREATE TABLE gpkg_geometry_columns (
  table_name TEXT NOT NULL, column_name TEXT NOT NULL, geometry_type_name TEXT NOT NULL,
  srs_id INTEGER NOT NULL, z TINYINT NOT NULL, m TINYINT NOT NULL,
  CONSTRAINT pk_geom_cols PRIMARY KEY (table_name, column_name),
  CONSTRAINT uk_gc_table_name UNIQUE (table_name),
  CONSTRAINT fk_gc_tn FOREIGN KEY (table_name) REFERENCES gpkg_contents(table_name),
  CONSTRAINT fk_gc_srs FOREIGN KEY (srs_id) REFERENCES gpkg_spatial_ref_sys (srs_id));
CREATE TABLE runs (
  fid INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, geom LINESTRING,
  run_id TEXT NOT NULL UNIQUE, name TEXT, route_id TEXT, source TEXT, start_time DATETIME,
  start_ns INTEGER, start_chainage_m REAL, end_chainage_m REAL, chainage_sigma_m REAL,
  events INTEGER);
CREATE TABLE sites (
  fid INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, geom LINESTRING,
  site_id TEXT NOT NULL UNIQUE, route_id TEXT, condition TEXT, confidence REAL,
  runs_seen INTEGER, runs_passed INTEGER, first_seen DATETIME, last_seen DATETIME,
  start_chainage_m REAL, end_chainage_m REAL);
CREATE TABLE detections (
  id INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, run_id TEXT NOT NULL, event_id INTEGER NOT NULL,
  condition INTEGER, confidence REAL, start_chainage_m REAL, end_chainage_m REAL,
  stamp_ns INTEGER, latitude_deg REAL, longitude_deg REAL, end_latitude_deg REAL,
  end_longitude_deg REAL, UNIQUE (run_id, event_id));
CREATE TABLE track_points (
  id INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, run_id TEXT NOT NULL, chainage_m REAL,
  latitude_deg REAL, longitude_deg REAL);
CREATE INDEX track_points_run ON track_points (run_id);
"""

_LAYERS = (("runs", "features", "runs: one row per run added, its track"),
           ("sites", "features", "sites: low adhesion merged over the runs"),
           ("detections", "attributes", "detections: every run's final events"),
           ("track_points", "attributes", "track_points: every run's track"))


def _create(db: sqlite3.Connection) -> None:
    db.executescript(_CORE)
    db.execute(f"PRAGMA application_id = {APPLICATION_ID}")
    db.execute(f"PRAGMA user_version = {USER_VERSION}")
    db.executemany("INSERT INTO gpkg_spatial_ref_sys VALUES (?, ?, ?, ?, ?, ?)", [
        ("WGS 84 geodetic", WGS84, "EPSG", WGS84, _WGS84_WKT, "longitude/latitude (WGS 84)"),
        ("Undefined cartesian SRS", -1, "NONE", -1, "undefined", "undefined cartesian"),
        ("Undefined geographic SRS", 0, "NONE", 0, "undefined", "undefined geographic")])
    for name, kind, text in _LAYERS:
        srs = WGS84 if kind == "features" else None
        db.execute("INSERT INTO gpkg_contents (table_name, data_type, identifier, description, "
                   "srs_id) VALUES (?, ?, ?, ?, ?)", (name, kind, name, text, srs))
        if kind == "features":
            db.execute("INSERT INTO gpkg_geometry_columns VALUES (?, 'geom', 'LINESTRING', ?, "
                       "0, 0)", (name, WGS84))


class SiteStore:
    """A GeoPackage site store (``path``), or one in memory (None) for a map without ``--db``."""

    def __init__(self, path: str | Path | None) -> None:
        self.path = None if path is None else Path(path)
        fresh = self.path is None or not self.path.exists() or self.path.stat().st_size == 0
        try:
            self.db = sqlite3.connect(":memory:" if self.path is None else str(self.path))
            if fresh:
                _create(self.db)
                self.db.commit()
            self._check()
        except sqlite3.DatabaseError as exc:
            raise StoreError(f"{self.path}: not a GeoPackage site store ({exc})") from None

    def _check(self) -> None:
        app = self.db.execute("PRAGMA application_id").fetchone()[0]
        tables = {r[0] for r in self.db.execute(
            "SELECT name FROM sqlite_master WHERE type = 'table'")}
        missing = {"runs", "sites", "detections", "track_points", "gpkg_contents"} - tables
        if app != APPLICATION_ID or missing:
            raise StoreError(f"{self.path}: not a site store of rail-adhesion map "
                             f"(application id {app:#x}, missing tables: "
                             f"{', '.join(sorted(missing)) or 'none'})")

    def close(self) -> None:
        self.db.close()

    def __enter__(self) -> SiteStore:
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()

    def run_ids(self) -> set[str]:
        return {r[0] for r in self.db.execute("SELECT run_id FROM runs")}

    def add_runs(self, runs: Iterable[RunRecord]) -> int:
        """Add the runs not in the store yet (by id); returns how many were new."""
        known, added = self.run_ids(), 0
        for run in runs:
            if run.run_id in known:
                continue
            known.add(run.run_id)
            added += 1
            self.db.execute(
                "INSERT INTO runs (geom, run_id, name, route_id, source, start_time, start_ns, "
                "start_chainage_m, end_chainage_m, chainage_sigma_m, events) "
                "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (linestring_blob([(lon, lat) for _x, lat, lon in run.track]), run.run_id,
                 run.name, run.route_id, run.source, iso_utc(run.start_ns), run.start_ns,
                 run.start_chainage_m, run.end_chainage_m, run.chainage_sigma_m,
                 len(run.detections)))
            self.db.executemany(
                "INSERT INTO detections (run_id, event_id, condition, confidence, "
                "start_chainage_m, end_chainage_m, stamp_ns, latitude_deg, longitude_deg, "
                "end_latitude_deg, end_longitude_deg) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                [tuple(vars(d).values()) for d in run.detections])
            self.db.executemany(
                "INSERT INTO track_points (run_id, chainage_m, latitude_deg, longitude_deg) "
                "VALUES (?, ?, ?, ?)", [(run.run_id, *p) for p in run.track])
        self.db.commit()
        return added

    def runs(self) -> list[RunRecord]:
        """Every run in the store, as it was added (ordered by run id)."""
        detections: dict[str, list[Detection]] = {}
        for row in self.db.execute(
                "SELECT run_id, event_id, condition, confidence, start_chainage_m, "
                "end_chainage_m, stamp_ns, latitude_deg, longitude_deg, end_latitude_deg, "
                "end_longitude_deg FROM detections ORDER BY run_id, event_id"):
            detections.setdefault(row[0], []).append(Detection(*_nan(row)))
        tracks: dict[str, list[tuple[float, float, float]]] = {}
        for run_id, x, lat, lon in self.db.execute(
                "SELECT run_id, chainage_m, latitude_deg, longitude_deg FROM track_points "
                "ORDER BY run_id, id"):
            tracks.setdefault(run_id, []).append((x, lat, lon))
        return [RunRecord(run_id, name, route_id, source, start_ns, x0, x1, sigma,
                          tuple(tracks.get(run_id, ())), tuple(detections.get(run_id, ())))
                for run_id, name, route_id, source, start_ns, x0, x1, sigma in self.db.execute(
                    "SELECT run_id, name, route_id, source, start_ns, start_chainage_m, "
                    "end_chainage_m, chainage_sigma_m FROM runs ORDER BY run_id")]

    def write_sites(self, sites: Sequence[Site]) -> None:
        """Replace the ``sites`` layer (the merge is redone over all runs) and the extents."""
        self.db.execute("DELETE FROM sites")
        self.db.executemany(
            "INSERT INTO sites (geom, site_id, route_id, condition, confidence, runs_seen, "
            "runs_passed, first_seen, last_seen, start_chainage_m, end_chainage_m) "
            "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
            [(linestring_blob(s.coordinates), s.site_id, s.route_id, s.condition, s.confidence,
              s.runs_seen, s.runs_passed, iso_utc(s.first_seen_ns), iso_utc(s.last_seen_ns),
              s.start_chainage_m, s.end_chainage_m) for s in sites])
        for table in ("runs", "sites"):
            points = [p for (blob,) in self.db.execute(f"SELECT geom FROM {table}")
                      for p in linestring_points(blob)]
            box = ((min(p[0] for p in points), min(p[1] for p in points),
                    max(p[0] for p in points), max(p[1] for p in points)) if points
                   else (None,) * 4)
            self.db.execute("UPDATE gpkg_contents SET min_x = ?, min_y = ?, max_x = ?, "
                            "max_y = ?, last_change = strftime('%Y-%m-%dT%H:%M:%fZ','now') "
                            "WHERE table_name = ?", (*box, table))
        self.db.commit()


def _nan(row: tuple) -> tuple:
    """SQLite stores NaN as NULL: read NULL numbers back as NaN."""
    return tuple(math.nan if v is None else v for v in row)
