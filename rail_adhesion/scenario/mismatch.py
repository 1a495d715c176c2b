"""What the train knows apart from what is true: the scenario keys ``truth``, ``track_database``
and ``positioning`` (docs/interface.md "Scenario file", "The real vehicle and the model").

A scenario without these keys has the model as the truth: the simulated vehicle is the nominal
one, the database track is the true track (the same object) and the position is reported as the
odometry reads it. With them:

* ``truth.vehicle`` is the simulated vehicle (the top-level ``vehicle`` stays the nominal model
  of the estimator and detector); ``truth.creep_coefficient_scale`` k multiplies the real
  contact's Kalker coefficients (c11, c22, c23, c33, hence f11 … f33) by k;
* ``track_database`` builds the track the estimator and detector are given: every curve's
  radius × ``radius_scale``, its cant + ``cant_offset_mm`` (floored at 0: a database does not
  store adverse cant), transitions follow their curves, the first section lengthened by
  ``chainage_offset_m`` (features stored that much later) and the last one shortened by it
  when it can be, so that the route keeps its length; no alignment irregularity (a database
  holds the design geometry);
* ``positioning`` is applied by the simulator's sensors (odometry scale) and by the position
  message (GNSS noise on latitude/longitude).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from rail_adhesion.config import Reader
from rail_adhesion.physics.contact import ContactPatch
from rail_adhesion.physics.track import Section, Track
from rail_adhesion.physics.vehicle import Vehicle

__all__ = [
    "Positioning",
    "TrackDatabaseError",
    "database_track",
    "read_creep_scale",
    "read_positioning",
    "read_track_database",
    "scaled_contact",
]

#: contract range of truth.creep_coefficient_scale: 0 < k <= 1.5
MAX_CREEP_SCALE = 1.5
#: |cant offset| the check accepts [mm]: beyond any maintenance tolerance (±5 … ±15 mm)
MAX_CANT_OFFSET_MM = 100.0
#: |chainage offset| the check accepts [m]: survey datum errors are ±5 … ±30 m
MAX_CHAINAGE_OFFSET_M = 500.0
#: |odometry scale error| the check accepts: tachometers err by 0.5 … 2 %
MAX_ODOMETRY_SCALE_ERROR = 0.2
#: GNSS noise the check accepts [m, 1 sigma]: open sky 2 … 5 m
MAX_GNSS_NOISE_M = 1000.0


class TrackDatabaseError(ValueError):
    """The database track cannot be built (the offset leaves no first section)."""


@dataclass(frozen=True)
class Positioning:
    """What /train/position reports: distance × (1 + ``odometry_scale_error``), white noise of
    ``gnss_noise_m`` (1 sigma, each of north and east) on latitude/longitude. ``gnss`` says
    whether the fix is the GNSS one (true position + noise) or, as without the key, the
    database's latitude/longitude at the odometry chainage."""

    odometry_scale_error: float = 0.0
    gnss_noise_m: float = 0.0
    gnss: bool = False


@dataclass(frozen=True)
class TrackDatabase:
    radius_scale: float = 1.0
    cant_offset_mm: float = 0.0
    chainage_offset_m: float = 0.0


def read_track_database(rd: Reader, raw: Any) -> TrackDatabase:
    """``track_database``: radius scale, cant offset, chainage offset (all optional)."""
    key = "track_database"
    d = rd.mapping(raw, key, set(), {"radius_scale", "cant_offset_mm", "chainage_offset_m"})
    return TrackDatabase(
        radius_scale=rd.number(d.get("radius_scale", 1.0), f"{key}.radius_scale", ge=0.5,
                               le=2.0),
        cant_offset_mm=rd.number(d.get("cant_offset_mm", 0.0), f"{key}.cant_offset_mm",
                                 ge=-MAX_CANT_OFFSET_MM, le=MAX_CANT_OFFSET_MM, unit="mm"),
        chainage_offset_m=rd.number(d.get("chainage_offset_m", 0.0), f"{key}.chainage_offset_m",
                                    ge=-MAX_CHAINAGE_OFFSET_M, le=MAX_CHAINAGE_OFFSET_M,
                                    unit="m"),
    )


def read_positioning(rd: Reader, raw: Any) -> Positioning:
    """``positioning``: odometry scale error and GNSS noise (both optional)."""
    key = "positioning"
    d = rd.mapping(raw, key, set(), {"odometry_scale_error", "gnss_noise_m"})
    return Positioning(
        odometry_scale_error=rd.number(d.get("odometry_scale_error", 0.0),
                                       f"{key}.odometry_scale_error",
                                       ge=-MAX_ODOMETRY_SCALE_ERROR,
                                       le=MAX_ODOMETRY_SCALE_ERROR),
        gnss_noise_m=rd.number(d.get("gnss_noise_m", 0.0), f"{key}.gnss_noise_m", ge=0,
                               le=MAX_GNSS_NOISE_M, unit="m"),
        gnss=True,
    )


def read_creep_scale(rd: Reader, value: Any) -> float:
    return rd.number(value, "truth.creep_coefficient_scale", gt=0, le=MAX_CREEP_SCALE)


def scaled_contact(vehicle: Vehicle, creep_scale: float) -> Vehicle:
    """``vehicle`` whose contact patch has every Kalker coefficient × ``creep_scale`` (the
    patch geometry is kept, so the normal pressure and μQ are unchanged)."""
    if creep_scale == 1.0:
        return vehicle
    p = vehicle.patch
    patch = ContactPatch(p.semi_axis_x_m, p.semi_axis_y_m, p.shear_modulus_pa, p.poisson)
    patch._set_derived(p.c11 * creep_scale, p.c22 * creep_scale, p.c23 * creep_scale,
                       p.c33 * creep_scale)
    return dataclasses.replace(vehicle, patch=patch)


def database_track(track: Track, db: TrackDatabase) -> Track:
    """The track the on-board database stores (module docstring)."""
    sections = [_stored_section(s, db) for s in track.sections]
    offset = db.chainage_offset_m
    if offset != 0.0:
        first = sections[0]
        if first.length_m + offset <= 0.0:
            raise TrackDatabaseError(
                f"must leave the first section a length > 0 ({first.length_m:g} m "
                f"{offset:+g} m)")
        sections[0] = dataclasses.replace(first, length_m=first.length_m + offset)
        last = sections[-1]
        if len(sections) > 1 and last.kind == "straight" and last.length_m - offset > 0.0:
            sections[-1] = dataclasses.replace(last, length_m=last.length_m - offset)
    return Track(sections, rail_spacing_m=track.rail_spacing_m, geo_origin=track.geo_origin)


def _stored_section(s: Section, db: TrackDatabase) -> Section:
    if s.kind != "curve":
        return s
    cant_mm = max(0.0, (s.cant_mm or 0.0) + db.cant_offset_mm)
    return dataclasses.replace(s, radius_m=s.radius_m * db.radius_scale, cant_mm=cant_mm)
