"""Events of many runs merged into low-adhesion sites (docs/network.md §2 and docs/network.md §3).

Pure functions of the runs (:class:`rail_adhesion.network.runs.RunRecord`): the same runs give
the same sites whatever order they were added in, so a site store filled in batches holds the
same sites as one filled at once.
"""

from __future__ import annotations

import itertools
import math
import statistics
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from rail_adhesion.config.reader import Reader, default_config_dir, load_yaml, number
from rail_adhesion.network.runs import Detection, RunRecord

#: AdhesionEvent condition codes (rail_adhesion_msgs/msg/AdhesionEvent) and their names
CONDITION_NAMES = {0: "dry", 1: "wet", 2: "low", 3: "very_low", 4: "normal", 255: "unknown"}
_SEVERITY = {3: 4, 2: 3, 4: 2, 1: 1, 0: 0, 255: -1}  # tie-break: the worse condition wins
_NS_PER_DAY = 86_400e9


@dataclass(frozen=True)
class NetworkSettings:
    merge_sigmas: float = 3.0
    min_merge_m: float = 5.0
    confidence_half_life_days: float = 30.0
    track_spacing_m: float = 5.0


_FIELDS = {
    "merge_sigmas": number(gt=0, le=10),
    "min_merge_m": number(ge=0, le=1000, unit="m"),
    "confidence_half_life_days": number(gt=0, le=3650, unit="d"),
    "track_spacing_m": number(gt=0, le=1000, unit="m"),
}


def load_settings(path: str | Path | None = None) -> NetworkSettings:
    """config/network.yaml (or ``path``), validated; a bad value names its key."""
    path = Path(path) if path is not None else default_config_dir() / "network.yaml"
    raw = load_yaml(path)
    rd = Reader(path.name)
    top = rd.mapping(raw, "", {"network"}, set())
    return NetworkSettings(**rd.section(top["network"], "network", _FIELDS))


@dataclass(frozen=True)
class Site:
    """A stretch of one route where low adhesion was detected, merged over runs."""

    site_id: str
    route_id: str
    condition: str
    confidence: float
    runs_seen: int
    runs_passed: int
    first_seen_ns: int
    last_seen_ns: int
    start_chainage_m: float
    end_chainage_m: float
    coordinates: tuple[tuple[float, float], ...]  # (longitude, latitude), RFC 7946 order


def merge_distance_m(runs: Sequence[RunRecord], settings: NetworkSettings) -> float:
    """Default merge distance of a route's runs (docs/network.md §2): k·√2·σ_max, at least
    ``min_merge_m``."""
    sigma = max((r.chainage_sigma_m for r in runs), default=0.0)
    return max(settings.merge_sigmas * math.sqrt(2.0) * sigma, settings.min_merge_m)


def route_track(runs: Sequence[RunRecord], spacing_m: float) -> list[tuple[float, float, float]]:
    """The route's centre line from its runs' tracks: per ``spacing_m`` bin of chainage the
    median chainage, latitude and longitude of the points in it (position noise averages out)."""
    bins: dict[int, list[tuple[float, float, float]]] = defaultdict(list)
    for run in sorted(runs, key=lambda r: r.run_id):
        for x, lat, lon in run.track:
            bins[math.floor(x / spacing_m)].append((x, lat, lon))
    return [tuple(statistics.median(p[i] for p in bins[k]) for i in range(3))
            for k in sorted(bins)]


def _clusters(detections: list[Detection], merge_m: float) -> list[list[Detection]]:
    """Events whose extents overlap once widened by ``merge_m`` (connected, in chainage)."""
    out: list[list[Detection]] = []
    hi = -math.inf
    for d in sorted(detections, key=lambda d: (d.start_chainage_m, d.end_chainage_m,
                                               d.run_id, d.event_id)):
        if out and d.start_chainage_m <= hi + merge_m:
            out[-1].append(d)
            hi = max(hi, d.end_chainage_m)
        else:
            out.append([d])
            hi = d.end_chainage_m
    return out


def _weight(t_ref_ns: int, t_ns: int, half_life_days: float) -> float:
    return 0.5 ** (max(t_ref_ns - t_ns, 0) / (half_life_days * _NS_PER_DAY))


def _condition(members: list[Detection]) -> str:
    """The condition with the largest summed confidence (the worse one on a tie)."""
    score: dict[int, float] = defaultdict(float)
    for d in members:
        score[d.condition] += d.confidence
    best = max(score, key=lambda c: (score[c], _SEVERITY.get(c, -1)))
    return CONDITION_NAMES.get(best, str(best))


def _confidence(members: list[Detection], passed: list[RunRecord], t_ref_ns: int,
                half_life_days: float) -> float:
    """Independent detections combined, times the weighted share of runs that saw the site
    (docs/network.md §3)."""
    best: dict[str, Detection] = {}
    for d in members:
        if d.run_id not in best or d.confidence > best[d.run_id].confidence:
            best[d.run_id] = d
    miss, seen_w = 1.0, 0.0
    for run_id in sorted(best):
        d = best[run_id]
        w = _weight(t_ref_ns, d.stamp_ns, half_life_days)
        miss *= 1.0 - min(max(d.confidence, 0.0), 1.0) * w
        seen_w += w
    passed_w = sum(_weight(t_ref_ns, r.start_ns, half_life_days) for r in passed)
    share = seen_w / (seen_w + passed_w) if seen_w + passed_w > 0 else 0.0
    return (1.0 - miss) * share


def _interp(track, x: float) -> tuple[float, float] | None:
    """(lon, lat) at chainage ``x`` on the route's centre line (None off it)."""
    if not track or x < track[0][0] - 1e-9 or x > track[-1][0] + 1e-9:
        return None
    for (x0, la0, lo0), (x1, la1, lo1) in itertools.pairwise(track):
        if x0 <= x <= x1:
            f = 0.0 if x1 == x0 else (x - x0) / (x1 - x0)
            return (lo0 + f * (lo1 - lo0), la0 + f * (la1 - la0))
    return (track[0][2], track[0][1])


def _line(track, x0: float, x1: float, members: list[Detection]
          ) -> tuple[tuple[float, float], ...]:
    """The site's LineString: along the centre line from x0 to x1, else the events' own ends."""
    a, b = _interp(track, x0), _interp(track, x1)
    if a is not None and b is not None:
        inner = [(lon, lat) for x, lat, lon in track if x0 < x < x1]
        return (a, *inner, b) if a != b else (a, (b[0] + 1e-9, b[1]))
    ends = [(statistics.median(d.longitude_deg for d in members),
             statistics.median(d.latitude_deg for d in members)),
            (statistics.median(d.end_longitude_deg for d in members),
             statistics.median(d.end_latitude_deg for d in members))]
    if all(math.isfinite(v) for p in ends for v in p) and ends[0] != ends[1]:
        return tuple(ends)
    return ()  # no geographic origin: a site without geometry


def _route_sites(route_id: str, runs: list[RunRecord], settings: NetworkSettings,
                 merge_m: float | None) -> list[Site]:
    distance = merge_distance_m(runs, settings) if merge_m is None else merge_m
    track = route_track(runs, settings.track_spacing_m)
    t_ref = max([r.start_ns for r in runs] + [d.stamp_ns for r in runs for d in r.detections])
    sites, used = [], set()
    for members in _clusters([d for r in runs for d in r.detections], distance):
        x0 = statistics.median(d.start_chainage_m for d in members)
        x1 = statistics.median(d.end_chainage_m for d in members)
        seen = {d.run_id for d in members}
        passed = [r for r in runs if r.run_id not in seen
                  and r.start_chainage_m <= x0 and r.end_chainage_m >= x1]
        site_id = f"{route_id[:6]}@{x0:.0f}m"
        k = 2
        while site_id in used:
            site_id, k = f"{route_id[:6]}@{x0:.0f}m-{k}", k + 1
        used.add(site_id)
        sites.append(Site(
            site_id, route_id, _condition(members),
            _confidence(members, passed, t_ref, settings.confidence_half_life_days),
            len(seen), len(passed), min(d.stamp_ns for d in members),
            max(d.stamp_ns for d in members), x0, x1, _line(track, x0, x1, members)))
    return sites


def merge_sites(runs: Sequence[RunRecord], settings: NetworkSettings,
                merge_m: float | None = None) -> list[Site]:
    """Every route's sites, by route then chainage. ``merge_m`` None: the default distance
    (docs/network.md §2)."""
    if merge_m is not None and not (math.isfinite(merge_m) and merge_m >= 0):
        raise ValueError(f"merge distance must be finite and >= 0 m (got {merge_m})")
    by_route: dict[str, list[RunRecord]] = defaultdict(list)
    for run in sorted(runs, key=lambda r: r.run_id):
        by_route[run.route_id].append(run)
    return [s for route in sorted(by_route)
            for s in _route_sites(route, by_route[route], settings, merge_m)]


def routes(runs: Sequence[RunRecord], settings: NetworkSettings
           ) -> dict[str, tuple[tuple[float, float], ...]]:
    """Each route's centre line as (longitude, latitude) points, for drawing."""
    by_route: dict[str, list[RunRecord]] = defaultdict(list)
    for run in runs:
        by_route[run.route_id].append(run)
    return {route: tuple((lon, lat) for _x, lat, lon in
                         route_track(by_route[route], settings.track_spacing_m))
            for route in sorted(by_route)}
