"""What the network map takes from one recorded run: its id, route, extent and final events.

A run is read once, from its bag (docs/network.md §1): the final message of each event, the
chainage range the train covered, the reported chainage uncertainty and the track it drew
(latitude/longitude every few metres), so that the site store never rereads a bag.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import yaml

from rail_adhesion.io import topics
from rail_adhesion.io.bag import BagError, BagReader, message_class, read_run_info, resolve_bag
from rail_adhesion.io.cdr import STAMP_FIELDS, MessageCodec

_POSITION_FIELDS = (*STAMP_FIELDS, "chainage_m", "latitude_deg", "longitude_deg",
                    "chainage_variance_m2")
UNKNOWN_ROUTE = "unknown"


@dataclass(frozen=True)
class Detection:
    """The final state of one event of one run (its CLOSED message, or the last one seen)."""

    run_id: str
    event_id: int
    condition: int
    confidence: float
    start_chainage_m: float
    end_chainage_m: float
    stamp_ns: int
    latitude_deg: float
    longitude_deg: float
    end_latitude_deg: float
    end_longitude_deg: float


@dataclass(frozen=True)
class RunRecord:
    """One run as the site store keeps it."""

    run_id: str
    name: str
    route_id: str
    source: str
    start_ns: int
    start_chainage_m: float
    end_chainage_m: float
    chainage_sigma_m: float
    track: tuple[tuple[float, float, float], ...]  # (chainage_m, latitude_deg, longitude_deg)
    detections: tuple[Detection, ...]


def find_bags(paths: Iterable[str | os.PathLike]) -> list[Path]:
    """The bags named: a bag directory or ``.mcap`` file as it is, any other directory searched
    for bags (an ``evaluate`` output directory). A path that holds none is an error."""
    found: list[Path] = []
    for p in map(Path, paths):
        if not p.exists():
            raise BagError(f"{p}: no such run directory or bag")
        if p.is_file() or (p / "metadata.yaml").is_file():
            found.append(p)
            continue
        inside = sorted({m.parent for m in p.rglob("metadata.yaml")})
        if not inside:
            inside = sorted(p.rglob("*.mcap"))
        if not inside:
            raise BagError(f"{p}: holds no bag (no metadata.yaml or .mcap file under it)")
        found.extend(inside)
    return found


def run_id_of(path: str | os.PathLike) -> str:
    """A run's id: the SHA-256 of its MCAP file, so a run added twice (or a copy) is one run."""
    digest = hashlib.sha256()
    with open(resolve_bag(path), "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()[:16]


def route_id_of(info: dict[str, str]) -> str:
    """The route a run was on: a hash of its track's geographic origin and sections (two runs
    on one route share chainages); irregularity and adhesion are not part of the route."""
    text = info.get("file:scenario.yaml")
    if not text:
        return UNKNOWN_ROUTE
    track = (yaml.safe_load(text) or {}).get("track") or {}
    key = {"geo_origin": track.get("geo_origin"), "sections": track.get("sections")}
    return hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:10]


def _positions(reader: BagReader) -> list[tuple[int, float, float, float, float]]:
    """(stamp_ns, chainage, lat, lon, chainage variance) of every /train/position message."""
    from rclpy.serialization import deserialize_message  # deferred: rclpy

    cls = message_class(topics.POSITION.type_name)
    template = cls()
    template.header.frame_id = "map"
    codec = MessageCodec(template, _POSITION_FIELDS)
    out = []
    for _topic, _t, data in reader.raw([topics.POSITION.name]):
        values = codec.decode(data)
        if values is None:  # another frame id: the slow path
            values = codec.values_of(deserialize_message(data, cls))
        sec, nsec, x, lat, lon, var = values
        out.append((sec * 1_000_000_000 + nsec, x, lat, lon, var))
    return out


def _thin(positions, spacing_m: float) -> tuple[tuple[float, float, float], ...]:
    """The track drawn by the run: a point every ``spacing_m`` of chainage (and the last)."""
    track, next_x = [], -math.inf
    for _t, x, lat, lon, _v in positions:
        if x >= next_x and math.isfinite(lat) and math.isfinite(lon):
            track.append((float(x), float(lat), float(lon)))
            next_x = x + spacing_m
    if positions and track and track[-1][0] != positions[-1][1]:
        _t, x, lat, lon, _v = positions[-1]
        if math.isfinite(lat) and math.isfinite(lon):
            track.append((float(x), float(lat), float(lon)))
    return tuple(track)


def _final_events(reader: BagReader, run_id: str) -> tuple[Detection, ...]:
    """The last message of every event (events are published on open, update and close)."""
    last: dict[int, Detection] = {}
    if topics.ADHESION_EVENTS.name not in reader.topics:
        return ()
    for _topic, _t, m in reader.messages([topics.ADHESION_EVENTS.name]):
        last[int(m.event_id)] = Detection(
            run_id, int(m.event_id), int(m.condition), float(m.confidence),
            float(m.start_chainage_m), float(m.end_chainage_m),
            m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec,
            float(m.latitude_deg), float(m.longitude_deg), float(m.end_latitude_deg),
            float(m.end_longitude_deg))
    return tuple(last[k] for k in sorted(last))


def read_run(path: str | os.PathLike, track_spacing_m: float, run_id: str | None = None
             ) -> RunRecord:
    """A :class:`RunRecord` from a bag (rosbag2 directory or ``.mcap``); ``run_id`` if known
    already (:func:`run_id_of`)."""
    reader = BagReader(path)
    if topics.POSITION.name not in reader.topics:
        raise BagError(f"{path}: no {topics.POSITION.name} messages: the run's extent is unknown")
    positions = _positions(reader)
    if not positions:
        raise BagError(f"{path}: {topics.POSITION.name} is empty")
    info = read_run_info(path)
    run_id = run_id or run_id_of(path)
    chainages = [p[1] for p in positions]
    variances = [p[4] for p in positions if math.isfinite(p[4]) and p[4] >= 0]
    sigma_m = math.sqrt(max(variances)) if variances else 0.0
    return RunRecord(
        run_id=run_id, name=info.get("scenario_name", Path(path).name),
        route_id=route_id_of(info), source=str(path), start_ns=int(positions[0][0]),
        start_chainage_m=float(min(chainages)), end_chainage_m=float(max(chainages)),
        chainage_sigma_m=sigma_m, track=_thin(positions, track_spacing_m),
        detections=_final_events(reader, run_id))
