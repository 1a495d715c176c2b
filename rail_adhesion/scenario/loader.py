"""The scenario file: schema, validation, loading (docs/interface.md "Scenario file").

Everything is checked before anything runs; a bad file raises :class:`ScenarioError` with one
line naming the file and the dotted key, e.g.
``default.yaml: track.sections[2].radius_m: must be >= 100 m (got 50)``.

Optional keys and their defaults: ``seed`` 0; ``vehicle`` the packaged vehicle.yaml;
``track.geo_origin`` none (lat/lon are NaN); ``track.irregularity`` {kind: none};
``adhesion.default`` dry, ``adhesion.patches`` none; ``sensors.rate_hz`` 500,
``sensors.noise_scale`` 1.0, ``sensors.noise_file`` the packaged sensors.yaml (our addition).
A curve's ``cant_mm`` defaults to 0. Exactly one of ``speed_mps`` (constant speed) and
``speed_profile`` (the driver's demand along the route, docs/physics.md §5.4) is given.
Irregularity with ``kind: psd`` also accepts ``wavelength_min_m`` / ``wavelength_max_m``
(band, default 1–200 m, §5.3).

Paths (``vehicle``, ``sensors.noise_file``) are tried relative to the scenario file, then to the
package share root (so docs/interface.md's ``config/vehicle.yaml`` works), then to the config
directory. A bad vehicle file raises :class:`ConfigError` naming that file and key. The
irregularity is seeded from ``seed`` (its own stream, independent of the sensor noise).
"""

from __future__ import annotations

import dataclasses
import itertools
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rail_adhesion.config import ConfigError, default_config_dir, load_yaml
from rail_adhesion.config import Reader as _Reader
from rail_adhesion.physics.contact import CONDITIONS
from rail_adhesion.physics.speed_profile import SpeedProfile
from rail_adhesion.physics.track import (
    AdhesionMap,
    AlignmentIrregularity,
    GeoOrigin,
    Section,
    Track,
)
from rail_adhesion.physics.vehicle import SensorNoise, Vehicle, load_sensor_noise, load_vehicle
from rail_adhesion.scenario.mismatch import (
    Positioning,
    TrackDatabaseError,
    database_track,
    read_creep_scale,
    read_positioning,
    read_track_database,
    scaled_contact,
)

__all__ = [
    "MIN_RADIUS_M",
    "Scenario",
    "ScenarioError",
    "SensorSettings",
    "load_scenario",
    "scenario_from_dict",
]

MIN_RADIUS_M = 100.0
MAX_CANT_MM = 200.0  # above any line's maximum cant (UK 150–180 mm); guards arcsin(h/2b_r)
MAX_ROUTE_M = 2.0e6  # 2000 km: the track tables (0.25 m steps) stay below ≈ 0.5 GB
MAX_NAME_CHARS = 100  # the name becomes file and directory names
_NAME = re.compile(r"[a-z0-9_]+")


class ScenarioError(ConfigError):
    """Bad scenario input (one line naming the key); the CLI maps it to exit code 2."""


@dataclass(frozen=True)
class SensorSettings:
    """Sample rate and a common multiplier on every base noise std (0 = noise-free)."""

    rate_hz: float = 500.0
    noise_scale: float = 1.0
    noise: dict[str, SensorNoise] = field(default_factory=dict, compare=False)


@dataclass(frozen=True)
class Scenario:
    name: str
    seed: int
    speed_mps: float
    vehicle: Vehicle
    vehicle_path: Path
    track: Track
    adhesion: AdhesionMap
    sensors: SensorSettings
    source_path: Path | None
    raw: dict
    #: the simulated vehicle and contact (``truth``); None: the nominal ``vehicle``
    truth_vehicle: Vehicle | None = None
    truth_vehicle_path: Path | None = None
    #: what the on-board database says (``track_database``); None: the true ``track``
    database_track: Track | None = None
    positioning: Positioning = field(default_factory=Positioning)
    #: the driver's speed demand (``speed_profile``); None: constant ``speed_mps``. With a
    #: profile, ``speed_mps`` is its highest speed (what speed-dependent sizing uses).
    speed_profile: SpeedProfile | None = None

    def __post_init__(self) -> None:
        if self.speed_profile is None:
            object.__setattr__(self, "speed_profile", SpeedProfile.constant(self.speed_mps))
        # Absent keys: the model is the truth (the very same objects, so nothing changes).
        if self.truth_vehicle is None:
            object.__setattr__(self, "truth_vehicle", self.vehicle)
        if self.database_track is None:
            object.__setattr__(self, "database_track", self.track)

    @property
    def varying_speed(self) -> bool:
        """True when the scenario has a speed profile that is not one constant speed."""
        return not self.speed_profile.is_constant

    @property
    def duration_s(self) -> float:
        """Time to run the whole track [s]: at constant speed, or the ideal driver's time over
        the profile (the simulated train may take longer where adhesion is short)."""
        if self.varying_speed:
            return self.speed_profile.duration_s(self.track.length_m)
        return self.track.length_m / self.speed_mps


def _resolve(rd: _Reader, value: Any, key: str, base_dir: Path) -> Path:
    """A path relative to the scenario file, else to the package share root, else to the
    package config directory (so "vehicle.yaml" and "config/vehicle.yaml" both work)."""
    p = Path(rd.string(value, key))
    config_dir = default_config_dir()
    candidates = [p] if p.is_absolute() else [base_dir / p, config_dir.parent / p, config_dir / p]
    for c in candidates:
        if c.is_file():
            return c
    raise rd.fail(key, f"file not found: {value}")


def _sections(rd: _Reader, raw: Any) -> list[Section]:
    if not isinstance(raw, list) or not raw:
        raise rd.fail("track.sections", f"must be a non-empty list (got {_describe(raw)})")
    out: list[Section] = []
    for i, s in enumerate(raw):
        key = f"track.sections[{i}]"
        if not isinstance(s, dict):
            raise rd.fail(key, f"must be a mapping (got {_describe(s)})")
        if "kind" not in s:
            raise rd.fail(f"{key}.kind", "missing required key")
        kind = rd.string(s["kind"], f"{key}.kind", ("straight", "transition", "curve"))
        if kind == "curve":
            rd.mapping(s, key, {"kind", "length_m", "radius_m", "direction"}, {"cant_mm"})
        else:
            rd.mapping(s, key, {"kind", "length_m"}, set())
        length = rd.number(s["length_m"], f"{key}.length_m", gt=0, unit="m")
        if kind != "curve":
            out.append(Section(kind, length))
            continue
        radius = rd.number(s["radius_m"], f"{key}.radius_m", ge=MIN_RADIUS_M, unit="m")
        cant = rd.number(s.get("cant_mm", 0.0), f"{key}.cant_mm", ge=0, le=MAX_CANT_MM, unit="mm")
        direction = rd.string(s["direction"], f"{key}.direction", ("right", "left"))
        out.append(Section(kind, length, radius, cant, direction))
    for i, s in enumerate(out):
        if s.kind != "transition":
            continue
        near = [out[j].kind for j in (i - 1, i + 1) if 0 <= j < len(out)]
        if "transition" in near:
            raise rd.fail(f"track.sections[{i}]", "a transition may not adjoin another transition")
        if "curve" not in near:
            raise rd.fail(f"track.sections[{i}]",
                          "a transition needs a curve before or after it (nothing to ramp)")
    return out


def _describe(value: Any) -> str:
    return {dict: "mapping", list: "list", str: "string", type(None): "null"}.get(
        type(value), type(value).__name__)


def scenario_from_dict(d: Any, base_dir: str | Path, source: str = "<dict>") -> Scenario:
    """Validate a parsed scenario mapping and build the :class:`Scenario`.

    ``base_dir`` resolves the relative ``vehicle`` and ``sensors.noise_file`` paths.
    """
    base_dir = Path(base_dir)
    rd = _Reader(source, ScenarioError)
    top = rd.mapping(d, "", {"name", "track"},
                     {"seed", "vehicle", "adhesion", "sensors", "truth", "track_database",
                      "positioning", "speed_mps", "speed_profile"})
    name = rd.string(top["name"], "name")
    if len(name) > MAX_NAME_CHARS:
        raise rd.fail("name", f"must be at most {MAX_NAME_CHARS} characters (got {len(name)})")
    if not _NAME.fullmatch(name):
        raise rd.fail("name", f"must match [a-z0-9_]+ (got {name!r})")
    seed = rd.integer(top.get("seed", 0), "seed", ge=0)
    speed, profile = _speed(rd, top, source)
    if "vehicle" in top:
        vehicle_path = _resolve(rd, top["vehicle"], "vehicle", base_dir)
    else:
        vehicle_path = default_config_dir() / "vehicle.yaml"
    vehicle = load_vehicle(vehicle_path)  # its ConfigError names the vehicle file and key
    track = _track(rd, top["track"], seed, vehicle)
    truth_vehicle, truth_path = _truth(rd, top.get("truth"), vehicle, base_dir)
    if profile is not None and profile.duration_s(track.length_m) == float("inf"):
        raise rd.fail("speed_profile", "the profile stops for good before the track's end "
                      f"({track.length_m:g} m)")
    return Scenario(
        name=name, seed=seed, speed_mps=speed, vehicle=vehicle, vehicle_path=vehicle_path,
        track=track, adhesion=_adhesion(rd, top.get("adhesion", {}), track.length_m),
        sensors=_sensor_settings(rd, top.get("sensors", {}), base_dir),
        source_path=None, raw=dict(top), truth_vehicle=truth_vehicle,
        truth_vehicle_path=truth_path,
        database_track=_database(rd, top.get("track_database"), track),
        positioning=(read_positioning(rd, top["positioning"]) if "positioning" in top
                     else Positioning()),
        speed_profile=profile,
    )


def _speed(rd: _Reader, top: dict, source: str) -> tuple[float, SpeedProfile | None]:
    """``speed_mps`` (constant) or ``speed_profile`` (the demand along the route), not both;
    with a profile, the speed returned is its highest."""
    if "speed_profile" in top:
        if "speed_mps" in top:
            raise rd.fail("speed_profile", "give either speed_mps or speed_profile, not both")
        try:
            profile = SpeedProfile.read(top["speed_profile"], source)
        except ScenarioError:
            raise
        except ConfigError as exc:
            raise ScenarioError(exc.source, exc.key, exc.problem) from None
        return profile.max_speed_mps, profile
    if "speed_mps" not in top:
        raise rd.fail("speed_mps", "missing required key (or give speed_profile)")
    return rd.number(top["speed_mps"], "speed_mps", gt=0, unit="m/s"), None


def _truth(rd: _Reader, raw: Any, vehicle: Vehicle, base_dir: Path
           ) -> tuple[Vehicle | None, Path | None]:
    """``truth``: the simulated vehicle file and the real contact's Kalker scale."""
    if raw is None:
        return None, None
    t = rd.mapping(raw, "truth", set(), {"vehicle", "creep_coefficient_scale"})
    path = _resolve(rd, t["vehicle"], "truth.vehicle", base_dir) if "vehicle" in t else None
    truth = load_vehicle(path) if path is not None else vehicle
    if truth.rail_spacing_m != vehicle.rail_spacing_m:
        raise rd.fail("truth.vehicle", "must have the nominal vehicle's rail spacing "
                      f"({vehicle.rail_spacing_m:g} m, got {truth.rail_spacing_m:g})")
    scale = read_creep_scale(rd, t.get("creep_coefficient_scale", 1.0))
    return scaled_contact(truth, scale), path


def _database(rd: _Reader, raw: Any, track: Track) -> Track | None:
    if raw is None:
        return None
    db = read_track_database(rd, raw)
    try:
        return database_track(track, db)
    except TrackDatabaseError as exc:
        raise rd.fail("track_database.chainage_offset_m", str(exc)) from None
    except ValueError as exc:  # cant vs rail spacing
        raise rd.fail("track_database.cant_offset_mm", str(exc)) from None


def _track(rd: _Reader, raw: Any, seed: int, vehicle: Vehicle) -> Track:
    """``track``: its sections, the optional geographic origin and alignment irregularity."""
    trk = rd.mapping(raw, "track", {"sections"}, {"geo_origin", "irregularity"})
    sections = _sections(rd, trk["sections"])
    length = sum(s.length_m for s in sections)
    if length > MAX_ROUTE_M:  # checked before the track tables are allocated
        raise rd.fail("track.sections", f"route of {length:g} m is longer than the limit "
                                        f"{MAX_ROUTE_M:g} m; split it into several scenarios")
    geo = _geo_origin(rd, trk["geo_origin"]) if "geo_origin" in trk else None
    irregularity = (_irregularity(rd, trk["irregularity"], seed, length)
                    if "irregularity" in trk else None)
    try:
        return Track(sections, rail_spacing_m=vehicle.rail_spacing_m, geo_origin=geo,
                     irregularity=irregularity)
    except ValueError as exc:  # cant vs rail spacing; the checks above catch the rest
        raise rd.fail("track.sections", str(exc)) from None


def _geo_origin(rd: _Reader, raw: Any) -> GeoOrigin:
    key = "track.geo_origin"
    g = rd.mapping(raw, key, {"lat_deg", "lon_deg"}, {"heading_deg"})
    geo = GeoOrigin(
        lat_deg=rd.number(g["lat_deg"], f"{key}.lat_deg", ge=-90, le=90, unit="deg"),
        lon_deg=rd.number(g["lon_deg"], f"{key}.lon_deg", ge=-180, le=180, unit="deg"),
        heading_deg=rd.number(g.get("heading_deg", 0.0), f"{key}.heading_deg", ge=0, lt=360,
                              unit="deg"),
    )
    if abs(geo.lat_deg) > 89.0:
        raise rd.fail(f"{key}.lat_deg", "must be within ±89 deg (local plane)")
    return geo


def _irregularity(rd: _Reader, ir: Any, seed: int, length_m: float
                  ) -> AlignmentIrregularity | None:
    """``track.irregularity``: none, or a PSD of a level over a wavelength band (§5.3)."""
    key = "track.irregularity"
    if not isinstance(ir, dict):
        raise rd.fail(key, f"must be a mapping (got {_describe(ir)})")
    if "kind" not in ir:
        raise rd.fail(f"{key}.kind", "missing required key")
    kind = rd.string(ir["kind"], f"{key}.kind", ("none", "psd"))
    if kind == "none":
        rd.mapping(ir, key, {"kind"}, set())
        return None
    rd.mapping(ir, key, {"kind", "level"}, {"wavelength_min_m", "wavelength_max_m"})
    level = rd.string(ir["level"], f"{key}.level", ("low", "high"))
    lo = rd.number(ir.get("wavelength_min_m", 1.0), f"{key}.wavelength_min_m", gt=0, unit="m")
    hi = rd.number(ir.get("wavelength_max_m", 200.0), f"{key}.wavelength_max_m", gt=lo,
                   unit="m")
    return AlignmentIrregularity(level, seed, length_m=length_m, wavelength_min_m=lo,
                                 wavelength_max_m=hi)


def _adhesion(rd: _Reader, raw: Any, length_m: float) -> AdhesionMap:
    """``adhesion``: the default condition and patches inside the track, none overlapping."""
    adh = rd.mapping(raw, "adhesion", set(), {"default", "patches"})
    default = rd.string(adh.get("default", "dry"), "adhesion.default", CONDITIONS)
    raw_patches = adh.get("patches", [])
    if not isinstance(raw_patches, list):
        raise rd.fail("adhesion.patches", f"must be a list (got {_describe(raw_patches)})")
    patches: list[tuple[float, float, str, int]] = []
    for i, p in enumerate(raw_patches):
        key = f"adhesion.patches[{i}]"
        p = rd.mapping(p, key, {"start_m", "end_m", "condition"}, set())
        start = rd.number(p["start_m"], f"{key}.start_m", ge=0, unit="m")
        end = rd.number(p["end_m"], f"{key}.end_m", gt=start, unit="m")
        if end > length_m:
            raise rd.fail(f"{key}.end_m",
                          f"must be <= the track length {length_m:g} m (got {end:g})")
        cond = rd.string(p["condition"], f"{key}.condition", CONDITIONS)
        patches.append((start, end, cond, i))
    for (s0, e0, _, i0), (s1, e1, _, i1) in itertools.pairwise(sorted(patches)):
        if s1 < e0:
            j = max(i0, i1)
            raise rd.fail(f"adhesion.patches[{j}]", f"overlaps patches[{min(i0, i1)}] "
                          f"([{s0:g}, {e0:g}) and [{s1:g}, {e1:g}))")
    return AdhesionMap(default, [(s, e, c) for s, e, c, _ in patches])


def _sensor_settings(rd: _Reader, raw: Any, base_dir: Path) -> SensorSettings:
    """``sensors``: sample rate, noise scale and the base noise file."""
    sen = rd.mapping(raw, "sensors", set(), {"rate_hz", "noise_scale", "noise_file"})
    rate = rd.number(sen.get("rate_hz", 500.0), "sensors.rate_hz", gt=0, le=1.0e5, unit="Hz")
    scale = rd.number(sen.get("noise_scale", 1.0), "sensors.noise_scale", ge=0)
    if "noise_file" in sen:
        noise = load_sensor_noise(_resolve(rd, sen["noise_file"], "sensors.noise_file", base_dir))
    else:
        noise = load_sensor_noise()
    return SensorSettings(rate_hz=rate, noise_scale=scale, noise=noise)


def load_scenario(path: str | Path | None = None) -> Scenario:
    """Load and validate a scenario file (``None`` → the packaged scenarios/default.yaml)."""
    path = Path(path) if path is not None else default_config_dir() / "scenarios" / "default.yaml"
    data = load_yaml(path, ScenarioError)
    scenario = scenario_from_dict(data, base_dir=path.parent, source=path.name)
    return dataclasses.replace(scenario, source_path=path)
