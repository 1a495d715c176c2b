"""The estimator's inputs and outputs: track inputs at one instant, one estimate, a batch run.

:func:`make_estimate` is the one place a :class:`CreepForceEstimate` is built, by the
per-stamp path and by the offline batch alike.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from rail_adhesion.estimation.longitudinal import LongitudinalOutput
from rail_adhesion.estimation.model import FY, MZ

__all__ = ["BatchEstimate", "CreepForceEstimate", "Health", "TrackInputs", "make_estimate"]

class TrackInputs(NamedTuple):
    """Known inputs at one instant (§7.2): u = [a_nc, Vκ, d(Vκ)/dt], plus κ, θ_c and V."""

    cant_deficiency_mps2: float
    track_yaw_rate_radps: float
    track_yaw_accel_radps2: float
    curvature_per_m: float
    cant_rad: float
    speed_mps: float

    @classmethod
    def straight(cls, speed_mps: float) -> TrackInputs:
        return cls(0.0, 0.0, 0.0, 0.0, 0.0, float(speed_mps))

    @classmethod
    def from_track(cls, curvature_per_m: float, cant_rad: float, curvature_gradient_per_m2: float,
                   speed_mps: float, accel_mps2: float = 0.0,
                   gravity_mps2: float = 9.81) -> TrackInputs:
        """a_nc = V²κ − g θ_c (§1, §5.2 small-angle form, as the simulator), d(Vκ)/dt =
        V² dκ/dx + V̇ κ (§4.2 "Transition term")."""
        v, k = float(speed_mps), float(curvature_per_m)
        return cls(v * v * k - gravity_mps2 * float(cant_rad), v * k,
                   v * v * float(curvature_gradient_per_m2) + float(accel_mps2) * k,
                   k, float(cant_rad), v)

    def vector(self) -> NDArray[np.float64]:
        return np.array([self.cant_deficiency_mps2, self.track_yaw_rate_radps,
                         self.track_yaw_accel_radps2])


_NAN4 = (math.nan, math.nan, math.nan, math.nan)


@dataclass(slots=True)
class CreepForceEstimate:
    """Filter output after one measurement update (physical units, track frame, §1).

    A plain record (slots, not frozen: a frozen dataclass sets each of its 23 fields through
    ``object.__setattr__``, ten times the cost of the record itself, once per stamp); nothing
    in the package changes one after it is returned — :func:`dataclasses.replace` makes a
    changed copy.

    ``force_covariance`` is the 2×2 covariance of (F_y, M_z) [N², N² m, N² m²]; ``state`` and
    ``state_variance`` follow :data:`rail_adhesion.estimation.model.STATE_NAMES`.
    Creepages (§8.2): ŝ_y = (ẏ̂ + r0 (dφ/dy) ẏ̂)/V − ψ̂ and ŝ_xL = aκ − λŷ/r0 − aψ̂̇/V
    (NaN below ``min_speed_mps``). ``innovation`` z − Cx̂⁻ − Du, ``nis`` = νᵀS⁻¹ν with ``nis_dof``
    degrees of freedom (χ² under a consistent filter). ``covariance_repairs`` counts how often
    the PSD guard had to clip an eigenvalue so far (health). ``calibrated`` is true once the
    straight-track auto-zero (:mod:`rail_adhesion.estimation.calibration`) has averaged every zeroed
    sensor over its minimum length; ``sensor_offsets`` are the offsets being subtracted
    [sensor units] (empty with calibration off).

    Health (cumulative counts since construction; :meth:`CreepForceEstimator.reset` clears
    them): ``rejected_updates`` = updates refused by the innovation χ² gate (NIS above
    ``gating.nis_threshold``) or because they would have made the state non-finite;
    ``nonfinite_readings`` = NaN/inf readings refused; ``resets`` = divergence resets (forces
    back to zero, covariance to P0); ``reset`` marks the output of the update that triggered
    one. A refused reading contributes nothing to ``nis``/``nis_dof``. ``force_rate`` =
    (dF̂_y/dt, dM̂_z/dt) [N/s, N m/s] from the integrated-random-walk rate states (0 for a
    random-walk force); the rate states are never part of ``state``.
    """

    t_s: float
    chainage_m: float
    sensor: str
    lateral_force_n: float
    yaw_moment_nm: float
    force_covariance: NDArray[np.float64]
    state: NDArray[np.float64]
    state_variance: NDArray[np.float64]
    creepage_lateral: float
    creepage_longitudinal_left: float
    innovation: NDArray[np.float64]
    nis: float
    nis_dof: int
    covariance_repairs: int = 0
    calibrated: bool = False
    sensor_offsets: Mapping[str, float] = field(default_factory=dict)
    rejected_updates: int = 0
    nonfinite_readings: int = 0
    resets: int = 0
    reset: bool = False
    force_rate: tuple[float, float] = (0.0, 0.0)
    response_log_likelihood: tuple[float, float, float, float] = _NAN4
    response_nis: tuple[float, float, float, float] = _NAN4
    #: the longitudinal channel of this stamp (:class:`~rail_adhesion.estimation.longitudinal.
    #: LongitudinalOutput`), None without the longitudinal sensors
    longitudinal: LongitudinalOutput | None = None
    #: whether the estimate may be judged (§7.13; the estimator stage sets it): false while
    #: the filter settles after its start or a reset, and (when required) until the auto-zero
    #: is calibrated; the detector holds its judgement until then
    valid: bool = True

    @property
    def lateral_force_std_n(self) -> float:
        return math.sqrt(self.force_covariance[0, 0])

    @property
    def yaw_moment_std_nm(self) -> float:
        return math.sqrt(self.force_covariance[1, 1])


class BatchEstimate(NamedTuple):
    """Outputs of :meth:`CreepForceEstimator.run_batch`, one row per sample after all of its
    updates (fields as :class:`CreepForceEstimate`, physical units); ``innovation``, ``nis``
    and ``applied`` have one column per reading block (``sensors``, canonical order)."""

    t_s: NDArray[np.float64]
    lateral_force_n: NDArray[np.float64]
    yaw_moment_nm: NDArray[np.float64]
    force_covariance: NDArray[np.float64]
    state: NDArray[np.float64]
    state_variance: NDArray[np.float64]
    creepage_lateral: NDArray[np.float64]
    creepage_longitudinal_left: NDArray[np.float64]
    innovation: NDArray[np.float64]
    nis: NDArray[np.float64]
    sensors: tuple[str, ...]
    #: per sample: auto-zero calibrated flag, offsets being subtracted (one column per sensor
    #: of ``offset_sensors``, the auto-zeroed ones), (dF̂_y/dt, dM̂_z/dt)
    calibrated: NDArray[np.bool_]
    offsets: NDArray[np.float64]
    offset_sensors: tuple[str, ...]
    force_rate: NDArray[np.float64]
    #: offset-corrected readings (one column per block of ``sensors``) and the effective
    #: inputs now, (a_nc, Vκ, d(Vκ)/dt, κ, θ_c): what the response bank is fed
    corrected: NDArray[np.float64]
    inputs_now: tuple
    #: which reading blocks were applied per sample, and the cumulative counters / reset flag
    #: of the outputs
    applied: NDArray[np.bool_]
    rejected_updates: NDArray[np.int64]
    covariance_repairs: NDArray[np.int64]
    resets: NDArray[np.int64]
    reset: NDArray[np.bool_]

    def sensor_offsets(self, k: int) -> dict[str, float]:
        """``CreepForceEstimate.sensor_offsets`` of sample ``k``."""
        return dict(zip(self.offset_sensors, self.offsets[k].tolist(), strict=True))


class Health(NamedTuple):
    """The health counters an estimate carries (:class:`CreepForceEstimate`)."""

    covariance_repairs: int
    rejected_updates: int
    nonfinite_readings: int
    resets: int
    reset: bool


def make_estimate(t_s: float, chainage_m: float, sensor: str, state: NDArray, variance: NDArray,
                  force_covariance: NDArray, creepages: tuple[float, float],
                  force_rate: tuple[float, float], innovation: NDArray, nis: float,
                  nis_dof: int, health: Health, calibrated: bool,
                  sensor_offsets: Mapping[str, float], response=None) -> CreepForceEstimate:
    """The estimate of one stamp; ``state``, ``variance`` are the 8 public states (physical
    units, :data:`~rail_adhesion.estimation.model.STATE_NAMES` order),
    ``response`` the response bank's (log-likelihoods, NIS) or None."""
    ll, q = response if response is not None else (_NAN4, _NAN4)
    # positional, in field order (once per stamp: keywords cost a third more)
    return CreepForceEstimate(
        t_s, chainage_m, sensor, float(state[FY]), float(state[MZ]), force_covariance, state,
        variance, creepages[0], creepages[1], innovation, nis, nis_dof,
        health.covariance_repairs, calibrated, sensor_offsets, health.rejected_updates,
        health.nonfinite_readings, health.resets, health.reset, force_rate, ll, q)
