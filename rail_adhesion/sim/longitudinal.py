"""The varying-speed truth simulator: speed profile, traction and braking, wheel slide and WSP
(docs/physics.md §4.6).

:class:`VaryingSpeedSimulator` integrates the 9-state model of
:mod:`rail_adhesion.sim.longitudinal_kernel` (the §4.2 lateral states plus chainage, speed and
the wheelset's angular velocity) with the controller that follows the scenario's
``speed_profile`` and the wheel-slide protection. It offers what the engines use of
:class:`rail_adhesion.sim.dynamics.Simulator` (``n_samples``, ``rate_hz``, ``dt_s``,
``step()``, ``take()``, ``run()``, ``prepare()``, ``done``); the whole route is integrated on
first use, since the number of samples depends on how the train meets the demand. Constant-speed
scenarios keep :class:`~rail_adhesion.sim.dynamics.Simulator`, unchanged
(:func:`simulator_for`).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from rail_adhesion.physics.speed_profile import SpeedProfile
from rail_adhesion.physics.track import AdhesionMap, Track
from rail_adhesion.physics.vehicle import Vehicle
from rail_adhesion.sim.dynamics import (
    STATE,
    ContactState,
    Simulator,
    TruthRecord,
    TruthSample,
    _Core,
    max_stable_step_s,
)

__all__ = ["VaryingSpeedSimulator", "simulator_for"]

#: samples integrated per compiled call (progress is reported between calls)
_CHUNK_SAMPLES = 4096
#: the run is cut at this multiple of the ideal driver's time plus a margin (a train that
#: cannot follow at all still ends)
_TIME_FACTOR, _TIME_MARGIN_S = 3.0, 120.0


def simulator_for(scenario, **kwargs):
    """The truth simulator of a scenario: constant speed → :class:`Simulator` (unchanged);
    a speed profile → :class:`VaryingSpeedSimulator`."""
    if scenario.varying_speed:
        return VaryingSpeedSimulator(scenario.truth_vehicle, scenario.track, scenario.adhesion,
                                     scenario.speed_profile, rate_hz=scenario.sensors.rate_hz,
                                     **kwargs)
    return Simulator.from_scenario(scenario, **kwargs)


class VaryingSpeedSimulator:
    """Truth at a fixed output rate along a speed profile (module docstring)."""

    def __init__(self, vehicle: Vehicle, track: Track, adhesion: AdhesionMap,
                 profile: SpeedProfile, rate_hz: float = 500.0, h_lambda: float = 1.0) -> None:
        if rate_hz <= 0:
            raise ValueError(f"rate_hz must be > 0 (got {rate_hz})")
        self.vehicle, self.track, self.adhesion, self.profile = vehicle, track, adhesion, profile
        self.rate_hz = float(rate_hz)
        self.dt_s = 1.0 / self.rate_hz
        self.speed_mps = profile.max_speed_mps
        self._core = _Core(vehicle, self.speed_mps, "fast")
        if not self._core.compiled:
            raise ValueError("a speed profile needs the conical profile without load transfer "
                             "(the compiled configuration)")
        self._h_lambda = float(h_lambda)
        self._record: TruthRecord | None = None
        self._extra: dict[str, np.ndarray] = {}
        self._k = 0
        self._irregularity = track.irregularity

    # -- constants and tables -----------------------------------------------------------------
    def _constants(self) -> np.ndarray:
        v, lon = self.vehicle, self.vehicle.longitudinal
        r0 = v.rolling_radius_m
        patch = v.patch
        # the rotation's stiffness: 2 f r0²/(V I_yy), f the larger Kalker coefficient
        f_max = max(patch.f11_n, patch.f22_n)
        rot_step_per_v = lon.spin_inertia_kgm2 / (1.25 * 2.0 * f_max * r0 * r0) * self._h_lambda
        lat_step = max_stable_step_s(v, self.speed_mps, self._h_lambda)
        return np.array([
            v.total_mass_kg, r0, lon.spin_inertia_kgm2, lon.davis_a_n, lon.davis_b_nspm,
            lon.davis_c_ns2pm2, lon.max_traction_force_n, lon.max_brake_force_n,
            lon.speed_gain_nspm, lon.wsp_release_creepage, lon.wsp_readhesion_creepage,
            lon.wsp_min_release_s, lon.wsp_reapply_s, lon.wsp_cut_fraction, lon.min_speed_mps,
            lon.stop_speed_mps, v.gravity_mps2, lat_step, self.speed_mps, rot_step_per_v,
            self.dt_s, self.track.length_m,
        ], dtype=np.float64)

    def _table(self, step_m: float) -> tuple[np.ndarray, float]:
        """Track inputs on the grid x0 + i·step (κ, θ_c, y_t, y_t′ at the nodes; dκ/dx and the
        condition at the cell's middle)."""
        tr = self.track
        x0 = -1.0
        xs = x0 + step_m * np.arange(math.ceil((tr.length_m + 2.0) / step_m) + 2)
        mid = xs + 0.5 * step_m
        # the tabulated irregularity, as the constant-speed Simulator uses (its error bound:
        # TabulatedIrregularity), also for the samples' truth
        model = tr.irregularity_model
        self._irregularity = tr.irregularity
        if model is not None and hasattr(model, "tabulated"):
            self._irregularity = model.tabulated(x0 - 1.0, xs[-1] + 1.0)
        y_t, y_tp = self._irregularity(xs)
        table = np.column_stack([
            tr.curvature(xs), tr.cant_rad(xs), tr.curvature_gradient(mid),
            np.broadcast_to(y_t, xs.shape), np.broadcast_to(y_tp, xs.shape),
            self.adhesion.condition_code(mid).astype(np.float64)])
        return np.ascontiguousarray(table, dtype=np.float64), x0

    def _initial(self) -> tuple[np.ndarray, np.ndarray]:
        """State at t = 0 (the profile's first speed, rolling) and the controller's memory."""
        first = self.profile.points[0]
        z = np.zeros(9)
        z[7] = first.speed_mps
        z[8] = first.speed_mps / self.vehicle.rolling_radius_m
        mem = np.zeros(9)
        mem[1] = 1.0
        if first.speed_mps == 0.0:
            mem[3], mem[4] = 1.0, first.dwell_s
        return z, mem

    # -- integration ------------------------------------------------------------------------
    def _integrate(self, progress: Callable[[float], None] | None) -> None:
        from rail_adhesion.sim import longitudinal_kernel as lk  # deferred: numba

        table, x0 = self._table(lk.TABLE_STEP_M)
        pts = self.profile.points
        pc = np.array([p.chainage_m for p in pts], dtype=np.float64)
        pv = np.array([p.speed_mps for p in pts], dtype=np.float64)
        pd = np.array([p.dwell_s for p in pts], dtype=np.float64)
        lc = self._constants()
        core = self._core
        z, mem = self._initial()
        t_max = (_TIME_FACTOR * self.profile.duration_s(self.track.length_m) + _TIME_MARGIN_S)
        n_max = int(t_max * self.rate_hz) + 1
        parts, n = [], 0
        while n < n_max:
            states, detail, extra, m, z = lk.integrate_route(
                z, mem, n * self.dt_s, min(_CHUNK_SAMPLES, n_max - n), table, x0, pc, pv, pd,
                core.kernel_presets, core.kernel_constants, lc)
            parts.append((states, detail, extra))
            n += m
            if progress is not None:
                progress(min(float(z[6]) / self.track.length_m, 1.0))
            if m < _CHUNK_SAMPLES:
                break
        self._finish(parts, n, lk.EXTRA_NAMES)

    def _finish(self, parts, n: int, extra_names) -> None:
        states = np.concatenate([p[0] for p in parts])
        detail = np.concatenate([p[1] for p in parts])
        extra = np.concatenate([p[2] for p in parts])
        self._extra = {name: extra[:, j] for j, name in enumerate(extra_names)}
        self._record = _truth_record(self, np.arange(n) / self.rate_hz, states, detail,
                                     self._extra)

    @property
    def record(self) -> TruthRecord:
        """The whole run's truth (integrated on first use)."""
        if self._record is None:
            self._integrate(None)
        return self._record

    @property
    def extra(self) -> dict[str, np.ndarray]:
        """Per-sample controller quantities (:data:`longitudinal_kernel.EXTRA_NAMES`)."""
        self.record  # noqa: B018 - integrates on first use
        return self._extra

    # -- the Simulator interface ------------------------------------------------------------
    @property
    def n_samples(self) -> int:
        return len(self.record)

    @property
    def done(self) -> bool:
        return self._k >= self.n_samples

    def prepare(self) -> None:
        self.record  # noqa: B018 - integrates on first use

    def step(self) -> TruthSample:
        if self._k >= self.n_samples:
            raise StopIteration("track end reached")
        self._k += 1
        return self.record.sample(self._k - 1)

    def __iter__(self):
        while self._k < self.n_samples:
            yield self.step()

    def take(self, n: int, progress: Callable[[float], None] | None = None) -> TruthRecord:
        if self._record is None:
            self._integrate(progress)
        end = min(self._k + max(int(n), 0), self.n_samples)
        rec = self.record
        part = TruthRecord(**{name: getattr(rec, name)[self._k:end]
                              for name in TruthRecord.__dataclass_fields__})
        self._k = end
        return part

    def run(self, progress: Callable[[float], None] | None = None) -> TruthRecord:
        return self.take(self.n_samples if self._record is not None else 1 << 62, progress)


def _truth_record(sim: VaryingSpeedSimulator, t: np.ndarray, states: np.ndarray,
                  detail: np.ndarray, extra: dict[str, np.ndarray]) -> TruthRecord:
    """The record of a varying-speed run; track inputs evaluated exactly at the samples'
    chainages (the kernel's table serves the substeps only)."""
    tr, g = sim.track, sim.vehicle.gravity_mps2
    s, v = states[:, 6], states[:, 7]
    kappa, cant = np.asarray(tr.curvature(s), float), np.asarray(tr.cant_rad(s), float)
    y_t, y_tp = sim._irregularity(s)
    data = {"t_s": t, "chainage_m": s, "speed_mps": v}
    data.update({name: states[:, j] for j, name in enumerate(STATE)})
    data.update(
        lateral_accel_mps2=detail[:, 1], yaw_accel_radps2=detail[:, 3],
        mass_lateral_accel_mps2=detail[:, 5], curvature_per_m=kappa, cant_rad=cant,
        cant_deficiency_mps2=v * v * kappa - g * cant,
        speed_curvature_rate_radps2=(v * v * np.asarray(tr.curvature_gradient(s), float)
                                     + kappa * extra["longitudinal_accel_mps2"]),
        segment=np.asarray(tr.segment(s)), condition=sim.adhesion.condition_code(s),
        irregularity_m=np.broadcast_to(y_t, s.shape), irregularity_slope=np.broadcast_to(
            y_tp, s.shape),
        angular_velocity_radps=states[:, 8],
        longitudinal_creepage=extra["longitudinal_creepage"],
        longitudinal_force_n=detail[:, 20] + detail[:, 23],
        longitudinal_accel_mps2=extra["longitudinal_accel_mps2"],
        traction_demand_n=extra["traction_demand_n"], drive_torque_nm=extra["drive_torque_nm"],
        wsp_active=extra["wsp_mode"] != 0.0, wheel_slide=extra["wheel_slide"],
        demanded_speed_mps=extra["demanded_speed_mps"])
    data.update({name: detail[:, 6 + j] for j, name in enumerate(ContactState._fields)
                 if name in TruthSample._fields})
    return TruthRecord(**{name: np.ascontiguousarray(
        data[name], dtype=np.uint8 if name in _CODES else np.float64)
        for name in TruthSample._fields})


_CODES = ("segment", "condition", "wsp_active", "wheel_slide")
