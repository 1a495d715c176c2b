"""What the body-mounted sensors see (docs/estimator.md §7.3 "Sensor models"), plus seeded noise.

Ideal readings from the truth (§7.3, z1–z5 and odometry)::

    wheelset_gyro                 = ψ̇ − Vκ cos θ_c     yaw rate about the canted track normal (z1)
    wheelset_accelerometer        = ÿ − a_nc + gφ       specific force, rolls with the wheelset (z2)
    bogie_gyro                    = −Vκ cos θ_c         suspended mass is yaw-fixed to the track
    bogie_accelerometer           = ÿ_s − a_nc          mass neither rolls nor yaws (z3)
    suspension_lateral_deflection = y − y_s             (z4)
    suspension_yaw_deflection     = ψ                   relative to the yaw-fixed mass (z5)
    odometry_chainage             = x,   odometry_speed = V
                                  (× (1 + e) with the scenario's positioning.odometry_scale_error e)

With a scenario ``positioning`` block the GNSS fix's east and north errors (white, 1 sigma
``gnss_noise_m``) are drawn too, from a stream of their own.

Noise: reading = ideal + bias + white, with bias ~ N(0, (s·bias_std)²) drawn once per run and
white ~ N(0, (s·white_std)²) per sample, s = the scenario's ``noise_scale``. ``white_std`` is
per sample at the configuration's reference rate and is rescaled by sqrt(rate/reference)
(constant noise density, see ``config/sensors.yaml``). Every sensor has its own random stream,
``SeedSequence(seed, spawn_key=(tag, crc32(name)))``: keyed by name, so adding, removing or
reordering sensors never changes another sensor's noise; the bias is the first draw of the stream.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from rail_adhesion.physics.vehicle import load_sensor_noise, load_weigh_spec
from rail_adhesion.sim.dynamics import TruthRecord, TruthSample

__all__ = [
    "GNSS_ERRORS",
    "LOAD_WEIGH",
    "LONGITUDINAL_SENSORS",
    "SENSOR_NAMES",
    "LoadWeigh",
    "NoiseSpec",
    "SensorSuite",
    "ideal_readings",
    "load_weigh",
    "sensor_stream",
]

#: Sensors in publication order (names as in ``config/sensors.yaml``).
SENSOR_NAMES: tuple[str, ...] = (
    "wheelset_gyro",
    "wheelset_accelerometer",
    "bogie_gyro",
    "bogie_accelerometer",
    "suspension_lateral_deflection",
    "suspension_yaw_deflection",
    "odometry_chainage",
    "odometry_speed",
)

#: Longitudinal sensors (docs/physics.md §4.6), read only with a speed profile
#: (:meth:`SensorSuite.measure_longitudinal`): axle tachometer ω and reference ground speed V.
LONGITUDINAL_SENSORS: tuple[str, ...] = ("axle_tacho", "reference_speed")

#: the GNSS receiver's stream name, and its two readings: east and north error [m]
GNSS_FIX = "gnss_fix"
LOAD_WEIGH = "load_weigh"  # the stream of the load-weigh error
GNSS_ERRORS = ("gnss_east_error_m", "gnss_north_error_m")

_STREAM_TAG = 0x73656E73  # "sens": keeps these streams apart from other users of the seed


@dataclass(frozen=True)
class NoiseSpec:
    """Effective noise of one sensor at the run's rate, after ``noise_scale``."""

    white_std: float
    bias_std: float


def ideal_readings(
    truth: TruthRecord | TruthSample, gravity_mps2: float = 9.81
) -> dict[str, NDArray[np.float64] | float]:
    """Noise-free sensor readings (§7.3) from a truth record (arrays) or one sample (floats)."""
    cos_cant = np.cos(truth.cant_rad)
    track_yaw_rate = truth.speed_mps * truth.curvature_per_m * cos_cant
    out = {
        "wheelset_gyro": truth.yaw_rate_radps - track_yaw_rate,
        "wheelset_accelerometer": (
            truth.lateral_accel_mps2 - truth.cant_deficiency_mps2 + gravity_mps2 * truth.roll_rad
        ),
        "bogie_gyro": -track_yaw_rate,
        "bogie_accelerometer": truth.mass_lateral_accel_mps2 - truth.cant_deficiency_mps2,
        "suspension_lateral_deflection": truth.lateral_m - truth.mass_lateral_m,
        "suspension_yaw_deflection": truth.yaw_rad,
        "odometry_chainage": truth.chainage_m,
        "odometry_speed": truth.speed_mps,
    }
    if isinstance(truth, TruthSample):
        return {k: float(v) for k, v in out.items()}
    return {k: np.asarray(v, dtype=float) for k, v in out.items()}


def _spec_from(entry, rate_hz: float, scale: float) -> NoiseSpec:
    """NoiseSpec from a :class:`rail_adhesion.physics.vehicle.SensorNoise` or a plain mapping."""
    if isinstance(entry, Mapping):
        white = float(entry["white_std"])
        ref = entry.get("reference_rate_hz")
        if ref is not None:
            white *= math.sqrt(rate_hz / float(ref))
        bias = float(entry["bias_std"])
    else:
        white = float(entry.white_std_at(rate_hz))
        bias = float(entry.bias_std)
    if white < 0 or bias < 0:
        raise ValueError("sensor noise standard deviations must be >= 0")
    return NoiseSpec(white_std=scale * white, bias_std=scale * bias)


def sensor_stream(seed: int, name: str) -> np.random.Generator:
    """Independent generator of one sensor, keyed by its name (module docstring)."""
    ss = np.random.SeedSequence(int(seed), spawn_key=(_STREAM_TAG, zlib.crc32(name.encode())))
    return np.random.default_rng(ss)


class SensorSuite:
    """Noisy sensors for one run: constant biases drawn at construction, white noise per sample.

    ``noise`` maps sensor name → :class:`rail_adhesion.physics.vehicle.SensorNoise` (from
    ``load_sensor_noise``) or a plain ``{"white_std": .., "bias_std": ..[, "reference_rate_hz":
    ..]}`` dict (white_std then per sample at ``rate_hz`` unless a reference rate is given).
    Sensors missing from ``noise`` are noise-free. :meth:`measure` (whole record) and
    :meth:`sample` (one truth sample) draw from the same streams, so measuring a record at once
    or sample by sample gives identical numbers.
    """

    def __init__(
        self,
        noise: Mapping[str, object] | None,
        rate_hz: float,
        noise_scale: float = 1.0,
        seed: int = 0,
        gravity_mps2: float = 9.81,
        positioning=None,
    ) -> None:
        if rate_hz <= 0:
            raise ValueError(f"rate_hz must be > 0 (got {rate_hz})")
        if noise_scale < 0:
            raise ValueError(f"noise_scale must be >= 0 (got {noise_scale})")
        noise = dict(noise or {})
        unknown = set(noise) - set(SENSOR_NAMES) - set(LONGITUDINAL_SENSORS)
        if unknown:
            raise ValueError(f"unknown sensor(s): {', '.join(sorted(unknown))}")
        self.rate_hz = float(rate_hz)
        self.noise_scale = float(noise_scale)
        self.seed = int(seed)
        self.gravity_mps2 = float(gravity_mps2)
        self.specs: dict[str, NoiseSpec] = {
            name: _spec_from(noise[name], self.rate_hz, self.noise_scale)
            if name in noise else NoiseSpec(0.0, 0.0)
            for name in SENSOR_NAMES
        }
        self._rngs = {name: sensor_stream(self.seed, name) for name in SENSOR_NAMES}
        # Bias first, always drawn (also at zero std) so the white stream never shifts.
        self.biases: dict[str, float] = {
            name: self.specs[name].bias_std * float(self._rngs[name].standard_normal())
            for name in SENSOR_NAMES
        }
        # the longitudinal sensors: their own streams, so the others never shift
        self.longitudinal_specs = {
            name: _spec_from(noise[name], self.rate_hz, self.noise_scale)
            if name in noise else NoiseSpec(0.0, 0.0) for name in LONGITUDINAL_SENSORS}
        self._long_rngs = {name: sensor_stream(self.seed, name) for name in LONGITUDINAL_SENSORS}
        self.longitudinal_biases = {
            name: spec.bias_std * float(self._long_rngs[name].standard_normal())
            for name, spec in self.longitudinal_specs.items()}
        # Positioning errors (scenario ``positioning``): the odometry's scale error, and the
        # GNSS fix's east/north noise from a stream of its own (the sensors' never shift).
        self.odometry_scale = 1.0 + float(getattr(positioning, "odometry_scale_error", 0.0))
        self.gnss = bool(getattr(positioning, "gnss", False))
        self.gnss_noise_m = float(getattr(positioning, "gnss_noise_m", 0.0))
        self._gnss_rng = sensor_stream(self.seed, GNSS_FIX)

    @classmethod
    def from_scenario(cls, scenario, noise: Mapping[str, object] | None = None) -> SensorSuite:
        """Suite for a scenario: its rate, noise_scale and seed; ``noise`` defaults to the
        scenario's ``sensors.noise`` if it has one, else the packaged ``config/sensors.yaml``
        (``rail_adhesion.physics.vehicle.load_sensor_noise``)."""
        if noise is None:
            noise = getattr(scenario.sensors, "noise", None)
        if noise is None:

            noise = load_sensor_noise()
        return cls(noise, scenario.sensors.rate_hz, scenario.sensors.noise_scale, scenario.seed,
                   scenario.vehicle.gravity_mps2, getattr(scenario, "positioning", None))

    def _ideal(self, truth):
        ideal = ideal_readings(truth, self.gravity_mps2)
        if self.odometry_scale != 1.0:  # the tachometer's wheel radius is off
            for name in ("odometry_chainage", "odometry_speed"):
                ideal[name] = ideal[name] * self.odometry_scale
        return ideal

    def measure(self, truth: TruthRecord) -> dict[str, NDArray[np.float64]]:
        """Noisy readings for every sample of ``truth`` (vectorised), one array per sensor;
        with a GNSS fix also its east and north errors [m] (:data:`GNSS_ERRORS`)."""
        ideal = self._ideal(truth)
        n = len(truth)
        out = {}
        for name in SENSOR_NAMES:
            white = self._rngs[name].standard_normal(n)
            out[name] = ideal[name] + self.biases[name] + self.specs[name].white_std * white
        if self.gnss:
            en = self.gnss_noise_m * self._gnss_rng.standard_normal((n, 2))
            out[GNSS_ERRORS[0]], out[GNSS_ERRORS[1]] = en[:, 0].copy(), en[:, 1].copy()
        return out

    def measure_longitudinal(self, truth: TruthRecord) -> dict[str, NDArray[np.float64]]:
        """Axle tachometer (ω) and reference ground speed (V) of every sample, noisy as the
        other sensors (the reference speed sees no odometry scale error: it does not come from
        the wheels). Call once per run, or block by block in order."""
        ideal = {"axle_tacho": np.asarray(truth.angular_velocity_radps, dtype=float),
                 "reference_speed": np.asarray(truth.speed_mps, dtype=float)}
        n = len(truth)
        return {name: ideal[name] + self.longitudinal_biases[name]
                + spec.white_std * self._long_rngs[name].standard_normal(n)
                for name, spec in self.longitudinal_specs.items()}

    def sample(self, truth: TruthSample) -> dict[str, float]:
        """Noisy readings for one truth sample (continues the same random streams)."""
        ideal = self._ideal(truth)
        out = {}
        for name in SENSOR_NAMES:
            white = float(self._rngs[name].standard_normal())
            out[name] = ideal[name] + self.biases[name] + self.specs[name].white_std * white
        if self.gnss:
            east, north = (self.gnss_noise_m * self._gnss_rng.standard_normal(2)).tolist()
            out[GNSS_ERRORS[0]], out[GNSS_ERRORS[1]] = east, north
        return out


@dataclass(frozen=True)
class LoadWeigh:
    """The load-weigh signal of a run (/vehicle/axle_load): one reading, published every
    ``every`` samples from the first."""

    load_n: float
    variance_n2: float
    every: int

    def sample_indices(self, n_samples: int) -> range:
        """The samples at which it is published."""
        return range(0, n_samples, self.every)


def load_weigh(scenario, spec=None) -> LoadWeigh:
    """The true axle load (the truth vehicle's) with one error drawn per run, N(0, σ W)
    from the scenario's seed; its variance is (σ W)² of the nominal load (what the system's
    datasheet states, not the truth)."""
    spec = spec if spec is not None else load_weigh_spec()
    w_true = float(scenario.truth_vehicle.axle_load_n)
    rng = sensor_stream(int(scenario.seed), LOAD_WEIGH)
    load_n = w_true * (1.0 + spec.relative_std * float(rng.standard_normal()))
    std_n = spec.relative_std * float(scenario.vehicle.axle_load_n)
    every = max(1, round(float(scenario.sensors.rate_hz) / spec.rate_hz))
    return LoadWeigh(load_n, std_n**2, every)
