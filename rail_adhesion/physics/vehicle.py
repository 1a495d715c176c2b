"""Vehicle and sensor-noise parameters: load, validate, document (docs/physics.md §6).

The paper's parameters are not published (§6.1); the packaged ``config/vehicle.yaml`` holds the
§6.3 defaults, built on the public set of §6.2, every value with unit and provenance. Loading is
strict: unknown keys, missing keys and implausible values raise :class:`ConfigError`, whose
one-line message names the file and the key.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rail_adhesion.config import (
    Field,
    Reader,
    boolean,
    default_config_dir,
    load_yaml,
    number,
    string,
)
from rail_adhesion.physics.contact import SPIN_METHODS, ContactPatch, preset_family
from rail_adhesion.physics.geometry import ConicalProfile, TabulatedProfile

__all__ = [
    "LONGITUDINAL_FIELDS",
    "LONGITUDINAL_SENSOR_NAMES",
    "SENSOR_NAMES",
    "SPIN_METHODS",
    "Longitudinal",
    "SensorNoise",
    "Vehicle",
    "load_sensor_noise",
    "load_vehicle",
    "load_weigh_spec",
    "vehicle_from_dict",
]


#: flange contact defaults (docs/physics.md §4.5): flange angle γ = 65° (60–70° in service
#: profiles), gauge-face friction μ_f = 0.3 (dry, unlubricated), flange contact radius
#: r0 + 20 mm (the flange root lies 15–25 mm above the tread's nominal radius)
FLANGE_ANGLE_RAD = math.radians(65.0)
FLANGE_FRICTION = 0.3
FLANGE_RADIUS_OFFSET_M = 0.02

# ---------------------------------------------------------------------------------------------
# Vehicle


@dataclass(frozen=True)
class Longitudinal:
    """Traction, braking and running resistance of one wheelset (§4.6), SI units.

    The defaults are placeholders of typical size for a passenger vehicle of the §6.3 axle load
    (m_t ≈ 11.4 t per wheelset): Davis A + B·V + C·V² ≈ 1.3 N/kN rolling resistance plus a
    sixteenth of a four-car unit's aerodynamic drag; force limits for ≈ 1.0 m/s² traction and
    ≈ 1.5 m/s² braking (realistic service and emergency rates); WSP thresholds of the order
    used by wheel-slide protection (release at 5 % creepage, cycles of 0.2–1 s).
    """

    spin_inertia_kgm2: float = 120.0        # I_yy, the wheelset (with discs) about its axle
    davis_a_n: float = 150.0                # A of the running resistance per wheelset
    davis_b_nspm: float = 5.0               # B [N s/m]
    davis_c_ns2pm2: float = 0.5             # C [N s²/m²]
    max_traction_force_n: float = 12000.0   # the drive's force limit at the rail
    max_brake_force_n: float = 17000.0      # the brake's force limit at the rail
    speed_gain_nspm: float = 10000.0        # the driver/controller's speed-error gain
    wsp_release_creepage: float = 0.05      # |ξ| above which WSP releases
    wsp_readhesion_creepage: float = 0.02   # |ξ| below which it re-applies
    wsp_min_release_s: float = 0.2          # shortest release
    wsp_reapply_s: float = 0.5              # ramp from the cut level back to the full demand
    wsp_cut_fraction: float = 0.0           # share of the demand kept during a release
    min_speed_mps: float = 0.5              # creepage denominators use max(V, this)
    stop_speed_mps: float = 0.1             # below this, at a demanded stop, the train stands


#: ``longitudinal`` section of vehicle.yaml (optional; every key has its default above).
LONGITUDINAL_FIELDS: dict[str, Field] = {
    "spin_inertia_kgm2": number(gt=0, le=2000.0, unit="kg m²", default=120.0),
    "davis_a_n": number(ge=0, le=1.0e4, unit="N", default=150.0),
    "davis_b_nspm": number(ge=0, le=1.0e3, unit="N s/m", default=5.0),
    "davis_c_ns2pm2": number(ge=0, le=100.0, unit="N s²/m²", default=0.5),
    "max_traction_force_n": number(gt=0, le=1.0e5, unit="N", default=12000.0),
    "max_brake_force_n": number(gt=0, le=1.0e5, unit="N", default=17000.0),
    "speed_gain_nspm": number(ge=0, le=1.0e6, unit="N s/m", default=10000.0),
    "wsp_release_creepage": number(gt=0, le=0.5, default=0.05),
    "wsp_readhesion_creepage": number(gt=0, le=0.5, default=0.02),
    "wsp_min_release_s": number(ge=0, le=5.0, unit="s", default=0.2),
    "wsp_reapply_s": number(gt=0, le=10.0, unit="s", default=0.5),
    "wsp_cut_fraction": number(ge=0, lt=1.0, default=0.0),
    "min_speed_mps": number(gt=0, le=5.0, unit="m/s", default=0.5),
    "stop_speed_mps": number(gt=0, le=1.0, unit="m/s", default=0.1),
}


@dataclass(frozen=True)
class Vehicle:
    """Single wheelset + suspended mass fixed in yaw (§4.1), all SI units.

    Field names follow the symbols of §6.3: m_w, I_w, W, M_s, k_y, c_y, k_x, c_x (per side),
    b_1, a, r0, λ, δ0, 2b_r, g, h_s, y_fl, k_fl.
    """

    wheelset_mass_kg: float
    wheelset_yaw_inertia_kgm2: float
    axle_load_n: float
    suspended_mass_kg: float
    lateral_stiffness_npm: float
    lateral_damping_nspm: float
    longitudinal_stiffness_npm: float
    longitudinal_damping_nspm: float
    spring_semi_spacing_m: float
    half_contact_spacing_m: float
    rolling_radius_m: float
    conicity: float
    contact_angle_rad: float
    profile: ConicalProfile | TabulatedProfile
    patch: ContactPatch
    preset_family: str = "paper"
    spin_method: str = "linear"
    flange_clearance_m: float = 0.007
    flange_stiffness_npm: float = 5.0e7
    flange_angle_rad: float = FLANGE_ANGLE_RAD
    flange_friction: float = FLANGE_FRICTION
    flange_radius_offset_m: float = FLANGE_RADIUS_OFFSET_M
    limit_to_friction: bool = True
    load_transfer: bool = False
    cg_height_m: float = 1.5
    gravity_mps2: float = 9.81
    rail_spacing_m: float = 1.50
    longitudinal: Longitudinal = dataclasses.field(default_factory=Longitudinal)
    source_path: Path | None = None

    # -- derived (§4.1, §4.3, §6.3) -----------------------------------------------------------

    @property
    def yaw_stiffness_nmprad(self) -> float:
        """k_ψ = 2 k_x b_1² [N m/rad] (§4.1)."""
        return 2.0 * self.longitudinal_stiffness_npm * self.spring_semi_spacing_m**2

    @property
    def yaw_damping_nmsprad(self) -> float:
        """c_ψ = 2 c_x b_1² [N m s/rad] (§4.1)."""
        return 2.0 * self.longitudinal_damping_nspm * self.spring_semi_spacing_m**2

    @property
    def gravitational_stiffness_npm(self) -> float:
        """K_gy = Wλ/a with N_L = N_R = W/2; ≈ 2Wλ/a with roll-equilibrium load transfer (§4.3)."""
        k = self.axle_load_n * self.conicity / self.half_contact_spacing_m
        return 2.0 * k if self.load_transfer else k

    @property
    def yaw_gravitational_stiffness_nmprad(self) -> float:
        """K_gψ = −Wλa [N m/rad], destabilising (§4.3)."""
        return -self.axle_load_n * self.conicity * self.half_contact_spacing_m

    @property
    def total_mass_kg(self) -> float:
        """m_w + M_s [kg]."""
        return self.wheelset_mass_kg + self.suspended_mass_kg

    @property
    def wheel_load_n(self) -> float:
        """Static wheel load Q = W/2 [N]."""
        return 0.5 * self.axle_load_n

    def with_changes(self, **changes: Any) -> Vehicle:
        """Copy with fields replaced; a conical profile is rebuilt from r0, λ, δ0, a.

        ``contact_angle_rad=None`` means δ0 = λ.
        """
        if "contact_angle_rad" in changes and changes["contact_angle_rad"] is None:
            changes["contact_angle_rad"] = changes.get("conicity", self.conicity)
        new = dataclasses.replace(self, **changes)
        if isinstance(self.profile, ConicalProfile) and "profile" not in changes:
            new = dataclasses.replace(new, profile=ConicalProfile(
                new.rolling_radius_m, new.conicity, new.contact_angle_rad,
                new.half_contact_spacing_m))
        return new


_VEHICLE_SCHEMA: dict[str, tuple[set[str], set[str]]] = {
    "": ({"wheelset", "suspended_mass", "suspension", "profile", "contact", "flange",
          "normal_load", "track", "constants"}, {"longitudinal"}),
    "profile": ({"kind", "conicity", "contact_angle_rad"}, {"table"}),
}

#: The sections read field by field (the profile's keys depend on its kind: read apart).
_VEHICLE_FIELDS: dict[str, dict[str, Field]] = {
    "constants": {"gravity_mps2": number(gt=0, unit="m/s²")},
    "wheelset": {
        "mass_kg": number(gt=0, unit="kg"),
        "yaw_inertia_kgm2": number(gt=0, unit="kg m²"),
        "axle_load_n": number(gt=0, unit="N"),
        "rolling_radius_m": number(gt=0, le=1.0, unit="m"),
        "half_contact_spacing_m": number(gt=0, le=1.5, unit="m"),
    },
    "suspended_mass": {"mass_kg": number(gt=0, unit="kg", nullable=True)},  # null: W/g − m_w
    "suspension": {
        "lateral_stiffness_npm": number(gt=0, unit="N/m"),
        "lateral_damping_nspm": number(ge=0, unit="N s/m"),
        "longitudinal_stiffness_npm": number(gt=0, unit="N/m"),
        "longitudinal_damping_nspm": number(ge=0, unit="N s/m"),
        "spring_semi_spacing_m": number(gt=0, le=3.0, unit="m"),
    },
    "contact": {
        "semi_axis_x_m": number(gt=0, le=0.05, unit="m"),
        "semi_axis_y_m": number(gt=0, le=0.05, unit="m"),
        "shear_modulus_pa": number(gt=0, unit="Pa"),
        "poisson": number(ge=0, le=0.5),
        "preset_family": string(),
        "spin_method": string(SPIN_METHODS),
        "limit_to_friction": boolean(default=True),
    },
    "flange": {"clearance_m": number(gt=0, le=0.05, unit="m"),
               "stiffness_npm": number(gt=0, unit="N/m"),
               "angle_rad": number(gt=0.5, lt=1.5, unit="rad", default=FLANGE_ANGLE_RAD),
               "friction_coefficient": number(ge=0, le=1.0, default=FLANGE_FRICTION),
               "radius_offset_m": number(ge=0, le=0.05, unit="m",
                                         default=FLANGE_RADIUS_OFFSET_M)},
    "normal_load": {"load_transfer": boolean(),
                    "cg_height_m": number(gt=0, le=5.0, unit="m")},
    "track": {"rail_spacing_m": number(gt=0.5, le=2.0, unit="m")},
}


def vehicle_from_dict(
    d: Any, source: str = "vehicle.yaml", base_dir: str | Path | None = None
) -> Vehicle:
    """Build and validate a :class:`Vehicle` from the ``vehicle.yaml`` structure.

    ``base_dir`` resolves a relative ``profile.table`` path (default: the config directory).
    """
    rd = Reader(source)
    top = rd.mapping(d, "", *_VEHICLE_SCHEMA[""])
    for name in sorted(_VEHICLE_SCHEMA[""][0]):  # every section's shape before any value
        schema = _VEHICLE_SCHEMA.get(name)
        if schema is None:
            fields = _VEHICLE_FIELDS[name]
            required = {k for k, f in fields.items() if f.required}
            schema = (required, set(fields) - required)
        rd.mapping(top[name], name, *schema)
    v = {name: rd.section(top[name], name, fields) for name, fields in _VEHICLE_FIELDS.items()
         if name != "contact"}
    longitudinal = _longitudinal(rd, top.get("longitudinal", {}))
    ws, g = v["wheelset"], v["constants"]["gravity_mps2"]
    m_w, w = ws["mass_kg"], ws["axle_load_n"]
    if w / g <= m_w:
        raise rd.fail("wheelset.axle_load_n",
                      f"W/g = {w / g:.0f} kg must exceed the wheelset mass {m_w:g} kg")
    m_s = v["suspended_mass"]["mass_kg"]
    r0, a = ws["rolling_radius_m"], ws["half_contact_spacing_m"]
    profile, lam, delta0 = _profile(rd, top["profile"], r0, a, base_dir)
    con = rd.section(top["contact"], "contact", _VEHICLE_FIELDS["contact"])
    patch = _contact_patch(rd, con)
    sus, fl, nl = v["suspension"], v["flange"], v["normal_load"]
    return Vehicle(
        wheelset_mass_kg=m_w, wheelset_yaw_inertia_kgm2=ws["yaw_inertia_kgm2"], axle_load_n=w,
        suspended_mass_kg=w / g - m_w if m_s is None else m_s,
        lateral_stiffness_npm=sus["lateral_stiffness_npm"],
        lateral_damping_nspm=sus["lateral_damping_nspm"],
        longitudinal_stiffness_npm=sus["longitudinal_stiffness_npm"],
        longitudinal_damping_nspm=sus["longitudinal_damping_nspm"],
        spring_semi_spacing_m=sus["spring_semi_spacing_m"], half_contact_spacing_m=a,
        rolling_radius_m=r0, conicity=float(lam), contact_angle_rad=float(delta0),
        profile=profile, patch=patch, preset_family=con["preset_family"],
        spin_method=con["spin_method"], flange_clearance_m=fl["clearance_m"],
        flange_stiffness_npm=fl["stiffness_npm"], flange_angle_rad=fl["angle_rad"],
        flange_friction=fl["friction_coefficient"], flange_radius_offset_m=fl["radius_offset_m"],
        limit_to_friction=con["limit_to_friction"], load_transfer=nl["load_transfer"],
        cg_height_m=nl["cg_height_m"], gravity_mps2=g,
        rail_spacing_m=v["track"]["rail_spacing_m"], longitudinal=longitudinal,
    )


def _longitudinal(rd: Reader, raw: Any) -> Longitudinal:
    """The optional ``longitudinal`` section (§4.6); re-adhesion below release."""
    lon = Longitudinal(**rd.section(raw, "longitudinal", LONGITUDINAL_FIELDS))
    if not lon.wsp_readhesion_creepage < lon.wsp_release_creepage:
        raise rd.fail("longitudinal.wsp_readhesion_creepage",
                      f"must be below wsp_release_creepage ({lon.wsp_release_creepage:g})")
    if not lon.stop_speed_mps < lon.min_speed_mps:
        raise rd.fail("longitudinal.stop_speed_mps",
                      f"must be below min_speed_mps ({lon.min_speed_mps:g})")
    return lon


def _profile(rd: Reader, prof: dict, r0: float, a: float, base_dir: str | Path | None
             ) -> tuple[ConicalProfile | TabulatedProfile, float, float]:
    """The wheel profile and its (λ, δ0): conical from the given values, or a table whose
    equivalent conicity and central contact angle stand in for null values."""
    kind = rd.string(prof["kind"], "profile.kind", ("conical", "table"))
    lam_raw, delta_raw = prof["conicity"], prof["contact_angle_rad"]
    if kind == "conical":
        if "table" in prof:
            raise rd.fail("profile.table", "only used with kind: table")
        lam = rd.number(lam_raw, "profile.conicity", gt=0, le=0.5)
        delta0 = lam if delta_raw is None else rd.number(
            delta_raw, "profile.contact_angle_rad", ge=0, le=0.5, unit="rad")
        return ConicalProfile(r0, lam, delta0, a), lam, delta0
    if "table" not in prof:
        raise rd.fail("profile.table", "missing required key (kind: table)")
    tpath = Path(rd.string(prof["table"], "profile.table"))
    if not tpath.is_absolute():
        tpath = Path(base_dir if base_dir is not None else default_config_dir()) / tpath
    try:
        profile = TabulatedProfile.from_file(tpath, half_spacing_m=a, nominal_radius_m=r0)
    except (OSError, ValueError) as exc:
        raise rd.fail("profile.table", f"cannot load {tpath}: {exc}") from None
    lam = profile.equivalent_conicity() if lam_raw is None else rd.number(
        lam_raw, "profile.conicity", gt=0, le=0.5)
    if not 0 < lam <= 0.5:
        raise rd.fail("profile.table", f"equivalent conicity {lam:.3g} outside (0, 0.5]")
    if delta_raw is None:
        g0 = profile.evaluate(0.0)
        delta0 = 0.5 * (g0.angle_left_rad + g0.angle_right_rad)
    else:
        delta0 = rd.number(delta_raw, "profile.contact_angle_rad", ge=0, le=0.5, unit="rad")
    return profile, lam, delta0


def _contact_patch(rd: Reader, con: dict) -> ContactPatch:
    """The nominal contact patch; its semi-axes within Kalker's table, a known preset family."""
    a_e, b_e = con["semi_axis_x_m"], con["semi_axis_y_m"]
    if not 0.1 <= a_e / b_e <= 10.0:
        raise rd.fail("contact.semi_axis_x_m",
                      f"a_e/b_e = {a_e / b_e:.3g} outside the Kalker table range [0.1, 10]")
    family = con["preset_family"]
    try:
        preset_family(family)
    except (ValueError, KeyError):
        raise rd.fail("contact.preset_family", f"unknown preset family {family!r}") from None
    try:
        return ContactPatch(a_e, b_e, con["shear_modulus_pa"], con["poisson"])
    except ValueError as exc:
        raise rd.fail("contact", str(exc)) from None


def load_vehicle(path: str | Path | None = None) -> Vehicle:
    """Load a vehicle file (``None`` → the packaged ``config/vehicle.yaml``)."""
    path = Path(path) if path is not None else default_config_dir() / "vehicle.yaml"
    data = load_yaml(path)
    vehicle = vehicle_from_dict(data, source=path.name, base_dir=path.parent)
    return dataclasses.replace(vehicle, source_path=path)


# ---------------------------------------------------------------------------------------------
# Sensor noise (config/sensors.yaml)

#: Sensors of §7.3 and their units; every one must appear in sensors.yaml.
SENSOR_NAMES: dict[str, str] = {
    "wheelset_gyro": "rad/s",
    "wheelset_accelerometer": "m/s^2",
    "bogie_gyro": "rad/s",
    "bogie_accelerometer": "m/s^2",
    "suspension_lateral_deflection": "m",
    "suspension_yaw_deflection": "rad",
    "odometry_chainage": "m",
    "odometry_speed": "m/s",
}
#: Longitudinal sensors (§4.6), optional in sensors.yaml (absent: noise-free).
LONGITUDINAL_SENSOR_NAMES: dict[str, str] = {
    "axle_tacho": "rad/s",
    "reference_speed": "m/s",
}


@dataclass(frozen=True)
class SensorNoise:
    """Base noise of one sensor: white noise std per sample at ``reference_rate_hz`` and the
    std of a constant per-run bias, both in ``unit``."""

    name: str
    unit: str
    white_std: float
    bias_std: float
    reference_rate_hz: float

    def white_std_at(self, rate_hz: float) -> float:
        """Per-sample white std at another rate, keeping the noise density: ∝ sqrt(rate)."""
        return self.white_std * math.sqrt(rate_hz / self.reference_rate_hz)


def load_sensor_noise(path: str | Path | None = None) -> dict[str, SensorNoise]:
    """Load ``sensors.yaml`` (``None`` → the packaged one); returns {sensor name: SensorNoise}."""
    path = Path(path) if path is not None else default_config_dir() / "sensors.yaml"
    rd = Reader(path.name)
    top = rd.mapping(load_yaml(path), "", {"reference_rate_hz", "sensors"}, {"load_weigh"})
    rate = rd.number(top["reference_rate_hz"], "reference_rate_hz", gt=0, unit="Hz")
    sensors = rd.mapping(top["sensors"], "sensors", set(SENSOR_NAMES),
                         set(LONGITUDINAL_SENSOR_NAMES))
    out = {}
    for name, unit in {**SENSOR_NAMES, **LONGITUDINAL_SENSOR_NAMES}.items():
        if name not in sensors:
            continue
        key = f"sensors.{name}"
        s = rd.mapping(sensors[name], key, {"unit", "white_std", "bias_std"}, set())
        got = rd.string(s["unit"], f"{key}.unit")
        if got != unit:
            raise rd.fail(f"{key}.unit", f"must be {unit!r} (got {got!r})")
        out[name] = SensorNoise(
            name=name, unit=unit,
            white_std=rd.number(s["white_std"], f"{key}.white_std", ge=0, unit=unit),
            bias_std=rd.number(s["bias_std"], f"{key}.bias_std", ge=0, unit=unit),
            reference_rate_hz=rate,
        )
    return out


@dataclass(frozen=True)
class LoadWeighSpec:
    """The load-weigh signal's error (relative 1σ, drawn once per run) and publication rate."""

    relative_std: float
    rate_hz: float


def load_weigh_spec(path: str | Path | None = None) -> LoadWeighSpec:
    """The ``load_weigh`` section of ``sensors.yaml`` (absent: 3 %, 1 Hz)."""
    path = Path(path) if path is not None else default_config_dir() / "sensors.yaml"
    rd = Reader(path.name)
    top = rd.mapping(load_yaml(path), "", {"reference_rate_hz", "sensors"}, {"load_weigh"})
    if "load_weigh" not in top:
        return LoadWeighSpec(0.03, 1.0)
    lw = rd.mapping(top["load_weigh"], "load_weigh", {"relative_std", "rate_hz"}, set())
    return LoadWeighSpec(
        relative_std=rd.number(lw["relative_std"], "load_weigh.relative_std", ge=0, le=0.5),
        rate_hz=rd.number(lw["rate_hz"], "load_weigh.rate_hz", gt=0, le=1000, unit="Hz"))
