"""The lean per-sample path of the estimator gives the numbers of the straightforward one.

``ReferenceEstimator`` keeps the per-sample algorithm as it was written before the lean path
(domain.md §7.5b: predict x̃ ← Φ̃x̃ + Γ̃u, P̃ ← Φ̃P̃Φ̃ᵀ + Q̃_d; scalar Joseph-form updates
(I − Kc̃)P̃(I − Kc̃)ᵀ + R_d KKᵀ with P̃ symmetrised after each; track inputs through the
``Track`` array API; one output per scalar update, merged per message with
``dataclasses.replace``). Both run the same pipeline stage on a simulator run of the default
scenario and must agree to 1e-9 of each output's scale; counters and flags exactly.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from rail_adhesion.config import default_config_dir
from rail_adhesion.estimation.estimator import CreepForceEstimate, CreepForceEstimator, _TrackTable
from rail_adhesion.estimation.model import FY, MZ, N_STATE, PSI, PSID, RATE_STATE_NAMES, YD, Y
from rail_adhesion.pipeline import engine
from rail_adhesion.pipeline.stages import EstimatorStage
from rail_adhesion.scenario.loader import load_scenario

REL_TOL = 1e-9
#: With divergence resets the filter restarts from P0 several times; in those transients the
#: state is ~10× more sensitive to the last-bit differences of the two algebraically equal
#: updates (the Joseph form and P − ggᵀ already differ by ~1e-10 on the forces in steady running).
REL_TOL_FAULTS = 1e-8


class ReferenceEstimator(CreepForceEstimator):
    """The per-sample path before the lean rewrite (numpy backend, sampled_data mode)."""

    def inputs_at(self, chainage_m, speed_mps, accel_mps2=0.0):
        from rail_adhesion.estimation.estimator import TrackInputs

        if self.track is None or not self.config.use_curve_inputs:
            return TrackInputs.straight(speed_mps)
        tr = self.track
        return TrackInputs.from_track(
            float(tr.curvature(chainage_m)), float(tr.cant_rad(chainage_m)),
            float(tr.curvature_gradient(chainage_m)), speed_mps, accel_mps2, self._gravity)

    def predict(self, dt_s, inputs):
        if dt_s <= 0.0:
            return
        u = self._effective(inputs).vector()
        h_max = self.config.max_predict_step_s
        n = 1 if dt_s <= h_max else math.ceil(dt_s / h_max)
        d = self.discrete(dt_s / n)
        for _ in range(n):
            self._x = d.phi @ self._x + d.gamma @ u
            self._p = d.phi @ self._p @ d.phi_t + d.qd

    def update(self, sensor, z, inputs, t_s=math.nan, chainage_m=math.nan):
        inputs_eff = self._effective(inputs)
        block = self.model.blocks[sensor]
        if block.pseudo:
            z = self.model.pseudo_lateral_m(inputs_eff.curvature_per_m)
        z = float(z)
        if not math.isfinite(z):
            self.nonfinite_readings += 1
            return self._ref_output(sensor, np.zeros(1), 0.0, 0, inputs_eff, t_s, chainage_m)
        h = self._c_s[sensor]
        z_eff = z - float(block.d_row(inputs_eff.cant_rad) @ inputs_eff.vector())
        r = self._rd[sensor]
        x, p = self._x, self._p
        ph = p @ h
        s = float(h @ ph) + r
        nu = z_eff - float(h @ x)
        with np.errstate(over="ignore", invalid="ignore"):
            nis = nu * nu / s
        gate = self.config.gating
        gated = gate.enabled and not self._released[self._index[sensor]]
        if not (math.isfinite(nis) and s > 0.0) or (gated and nis > gate.nis_threshold):
            return self._ref_refuse(sensor, nu, inputs_eff, t_s, chainage_m)
        x_prior = x.copy()
        k = ph / s
        x = x + k * nu
        self._x = x
        ikh = self._eye - k[:, None] * h
        self._p = ikh @ p @ ikh.T + (r * k)[:, None] * k  # Joseph form
        if not np.all(np.isfinite(x)):
            self._set(x_prior, p)
            return self._ref_refuse(sensor, nu, inputs_eff, t_s, chainage_m)
        self._consecutive[self._index[sensor]] = 0
        self._released[self._index[sensor]] = False
        self._n_updates += 1
        self._ref_guard_covariance()
        self._window_nis += min(nis, gate.nis_threshold)
        self._window_n += 1
        self._check_divergence()
        return self._ref_output(sensor, np.array([nu]), nis, 1, inputs_eff, t_s, chainage_m)

    def _ref_refuse(self, sensor, nu, inputs, t_s, chainage_m):
        gate = self.config.gating
        self.rejected_updates += 1
        b = self._index[sensor]
        self._consecutive[b] += 1
        if gate.enabled and self._consecutive[b] >= gate.max_consecutive_rejections:
            self._released[b] = True
        if gate.enabled:
            self._window_nis += gate.nis_threshold
            self._window_n += 1
            self._check_divergence()
        nu = nu if math.isfinite(nu) else 0.0
        return self._ref_output(sensor, np.array([nu]), 0.0, 0, inputs, t_s, chainage_m)

    def _ref_guard_covariance(self):
        p = 0.5 * (self._p + self._p.T)
        if self._n_updates % self.config.covariance_check_interval == 0:
            if not np.all(np.isfinite(p)):
                self._diverged()
                return
            w, v = np.linalg.eigh(p)
            floor = 1e-12 * max(float(w[-1]), 1.0)
            if w[0] < floor * 1e-3:
                self.covariance_repairs += 1
                p = (v * np.maximum(w, floor)) @ v.T
        self._p = p

    def _advance(self, t_s, chainage_m, speed_mps, accel_mps2):
        if self.t_s is not None and t_s < self.t_s - 1e-9:
            self.late_measurements += 1
            return None
        if (self._inputs is not None and chainage_m == self._chainage_m
                and speed_mps == self._speed_mps):
            now = self._inputs
        else:
            now = self.inputs_at(chainage_m, speed_mps, accel_mps2)
        if self.t_s is not None and t_s > self.t_s:
            if self._chainage_m is not None:
                mid = self.inputs_at(0.5 * (chainage_m + self._chainage_m),
                                     0.5 * (speed_mps + self._speed_mps), accel_mps2)
            else:
                mid = now
            self.predict(t_s - self.t_s, mid)
        self.t_s = float(t_s)
        self._chainage_m, self._speed_mps = float(chainage_m), float(speed_mps)
        self._inputs = now
        if "lateral_pseudo" in self._c_s:
            period = 1.0 / self._rate["lateral_pseudo"]
            if self._t_pseudo is None or t_s - self._t_pseudo >= period * (1.0 - 1e-6):
                self._t_pseudo = self.t_s
                if self.update("lateral_pseudo", None, now, t_s, chainage_m).reset:
                    self._reset_pending = True
        return now

    def process_many(self, readings, t_s, chainage_m, speed_mps, accel_mps2=0.0):
        if not self._finite_stamp(t_s, chainage_m, speed_mps, accel_mps2):
            return None
        inputs = self._advance(t_s, chainage_m, speed_mps, accel_mps2)
        if inputs is None or not readings:
            return None
        cal = self.calibration
        zone = cal.in_zone(chainage_m)
        outs = []
        for name, z in readings.items():
            z = float(z)
            if math.isfinite(z):
                z = cal.correct(name, z, t_s, chainage_m, speed_mps, zone)
            outs.append(self.update(name, z, inputs, t_s, chainage_m))
        last = outs[-1]
        return dataclasses.replace(
            last, sensor="+".join(readings), nis=float(sum(o.nis for o in outs)),
            nis_dof=int(sum(o.nis_dof for o in outs)),
            innovation=np.concatenate([o.innovation for o in outs]),
            reset=any(o.reset for o in outs))

    def process_stamp(self, messages, t_s, chainage_m, speed_mps, accel_mps2=0.0):
        """process_many on each message in turn; the last output, any reset reported."""
        outs = [self.process_many(m, t_s, chainage_m, speed_mps, accel_mps2) for m in messages]
        outs = [o for o in outs if o is not None]
        if not outs:
            return None
        return dataclasses.replace(outs[-1], reset=any(o.reset for o in outs))

    def _ref_output(self, sensor, nu, nis, dof, inputs, t_s, chainage_m):
        s = self._scales
        p = self._p
        x_all = self._x * s
        x = x_all[:N_STATE]
        var = p.diagonal()[:N_STATE] * self._scales_sq
        fc = p[FY:MZ + 1, FY:MZ + 1] * self._force_scale_sq
        ri = self._rate_index
        rate = (float(x_all[ri[RATE_STATE_NAMES[0]]]) if RATE_STATE_NAMES[0] in ri else 0.0,
                float(x_all[ri[RATE_STATE_NAMES[1]]]) if RATE_STATE_NAMES[1] in ri else 0.0)
        reset, self._reset_pending = self._reset_pending, False
        v = inputs.speed_mps
        m = self.model
        if v >= self.config.min_speed_mps:
            s_y = (x[YD] * (1.0 + m.rolling_radius_m * m.roll_per_m)) / v - x[PSI]
            s_xl = (m.half_spacing_m * inputs.curvature_per_m
                    - m.conicity * x[Y] / m.rolling_radius_m - m.half_spacing_m * x[PSID] / v)
        else:
            s_y = s_xl = math.nan
        return CreepForceEstimate(
            t_s=t_s, chainage_m=chainage_m, sensor=sensor,
            lateral_force_n=float(x[FY]), yaw_moment_nm=float(x[MZ]),
            force_covariance=fc, state=x, state_variance=var,
            creepage_lateral=float(s_y), creepage_longitudinal_left=float(s_xl),
            innovation=nu, nis=float(nis), nis_dof=dof,
            covariance_repairs=self.covariance_repairs,
            calibrated=self.calibration.calibrated,
            sensor_offsets=dict(self.calibration.offsets),
            rejected_updates=self.rejected_updates, nonfinite_readings=self.nonfinite_readings,
            resets=self.resets, reset=reset, force_rate=rate,
        )


ARRAY_FIELDS = ("force_covariance", "state", "state_variance", "innovation")
FLOAT_FIELDS = ("lateral_force_n", "yaw_moment_nm", "creepage_lateral",
                "creepage_longitudinal_left", "nis")
EXACT_FIELDS = ("t_s", "chainage_m", "sensor", "nis_dof", "covariance_repairs", "calibrated",
                "rejected_updates", "nonfinite_readings", "resets", "reset")


@pytest.fixture(scope="module")
def default_run():
    scenario = load_scenario(default_config_dir() / "scenarios" / "default.yaml")
    return engine.simulate(scenario)


def _stages(scenario):
    lean = EstimatorStage(scenario.vehicle, scenario.track, None, scenario.sensors.rate_hz)
    ref = EstimatorStage(scenario.vehicle, scenario.track, None, scenario.sensors.rate_hz)
    rates = {n: lean.estimator._rate[n] for n in lean.estimator.sensors}
    ref.estimator = ReferenceEstimator(scenario.vehicle, None, scenario.track,
                                       sensor_rates_hz=rates)
    return lean, ref


def _compare(lean_outs, ref_outs):
    """Worst difference per field relative to the field's largest magnitude over the run."""
    assert len(lean_outs) == len(ref_outs) > 0
    for name in EXACT_FIELDS:
        assert [getattr(o, name) for o in lean_outs] == [getattr(o, name) for o in ref_outs], name
    assert [o.sensor_offsets.keys() for o in lean_outs] == \
        [o.sensor_offsets.keys() for o in ref_outs]
    worst = {}
    series = {n: (np.array([getattr(o, n) for o in lean_outs], float),
                  np.array([getattr(o, n) for o in ref_outs], float))
              for n in (*FLOAT_FIELDS, "force_rate")}
    series["sensor_offsets"] = tuple(
        np.array([list(o.sensor_offsets.values()) for o in outs], float).reshape(len(outs), -1)
        for outs in (lean_outs, ref_outs))
    for name in ARRAY_FIELDS:
        a = [getattr(o, name) for o in lean_outs]
        b = [getattr(o, name) for o in ref_outs]
        assert [x.shape for x in a] == [y.shape for y in b], name
        series[name] = (np.concatenate([x.ravel() for x in a]),
                        np.concatenate([y.ravel() for y in b]))
    for name, (a, b) in series.items():
        assert np.array_equal(np.isfinite(a), np.isfinite(b)), name
        ok = np.isfinite(b)
        if not ok.any():
            continue
        scale = np.max(np.abs(b[ok]))
        worst[name] = float(np.max(np.abs(a[ok] - b[ok])) / scale) if scale > 0 else 0.0
    return worst


def _feed(stage, groups):
    outs = []
    for group in groups:
        out = stage.feed_group(group)
        if out is not None:
            outs.append(out)
    return outs


def test_lean_path_matches_reference_on_the_default_scenario(default_run):
    lean, ref = _stages(default_run.scenario)
    groups = list(engine.sensor_messages(default_run))
    lean_outs, ref_outs = _feed(lean, groups), _feed(ref, groups)
    worst = _compare(lean_outs, ref_outs)
    assert all(v != 0.0 for v in lean_outs[-1].sensor_offsets.values())  # auto-zero at work
    print("worst relative difference per field:", worst)
    assert max(worst.values()) <= REL_TOL, worst


def test_lean_path_matches_reference_through_refusals_and_resets(default_run):
    """Outliers (gate refusals, ungated release), NaN readings, a late reading, a dropout
    (split predict) and a run of wild readings that trips the divergence reset, fed to
    ``process_many`` directly: the lean path books them exactly as the reference."""
    scenario = default_run.scenario
    lean_stage, ref_stage = _stages(scenario)
    lean, ref = lean_stage.estimator, ref_stage.estimator
    r = default_run.readings
    t = default_run.truth.t_s
    rng = np.random.default_rng(3)
    lean_outs, ref_outs = [], []
    for k in range(9000):
        if 2000 <= k < 2100:
            continue  # a 0.2 s dropout of every sensor
        stamp = (float(t[k]), float(r["odometry_chainage"][k]), float(r["odometry_speed"][k]))
        imu = {"wheelset_gyro": float(r["wheelset_gyro"][k]),
               "wheelset_accelerometer": float(r["wheelset_accelerometer"][k])}
        if k % 97 == 5:
            imu["wheelset_gyro"] += 5.0 * rng.standard_normal()
        defl = {"suspension_lateral_deflection": float(r["suspension_lateral_deflection"][k]),
                "suspension_yaw_deflection": float(r["suspension_yaw_deflection"][k])}
        if k % 331 == 7:
            defl["suspension_lateral_deflection"] = math.nan
        if 4000 <= k < 7000:
            defl["suspension_lateral_deflection"] += 0.02 * rng.standard_normal()
        calls = [imu, {"bogie_accelerometer": float(r["bogie_accelerometer"][k])}, defl]
        for readings in calls:
            for est, outs in ((lean, lean_outs), (ref, ref_outs)):
                out = est.process_many(readings, *stamp)
                if out is not None:
                    outs.append(out)
        if k % 1000 == 999:  # a reading from the past: dropped by both
            for est in (lean, ref):
                assert est.process_many(imu, stamp[0] - 0.01, *stamp[1:]) is None
    last = ref_outs[-1]
    assert last.rejected_updates > 0 and last.nonfinite_readings > 0 and last.resets > 0
    assert lean.late_measurements == ref.late_measurements == 9
    worst = _compare(lean_outs, ref_outs)
    print("worst relative difference per field:", worst)
    assert max(worst.values()) <= REL_TOL_FAULTS, worst


def test_rank_one_update_equals_joseph_form():
    """P − g gᵀ (g = Pcᵀ/√s) against (I − Kc)P(I − Kc)ᵀ + R KKᵀ, K = Pcᵀ/s, on random
    well-scaled covariances; and the update leaves P exactly symmetric."""
    from rail_adhesion.physics.vehicle import load_vehicle

    rng = np.random.default_rng(11)
    est = CreepForceEstimator(load_vehicle())
    n = est._n
    for sensor in est.sensors:
        if sensor == "lateral_pseudo":
            continue
        a = rng.standard_normal((n, n))
        p = a @ a.T + 0.1 * np.eye(n)
        est.reset()
        est._x, est._p = np.zeros(n), p.copy()
        est._released[est._index[sensor]] = True  # ungated: the reading's value does not matter
        h, r = est._c_s[sensor], est._rd[sensor]
        est._apply(sensor, 1e-3, est.inputs_at(0.0, 30.0))
        k = p @ h / (h @ p @ h + r)
        ikh = np.eye(n) - np.outer(k, h)
        joseph = ikh @ p @ ikh.T + r * np.outer(k, k)
        assert np.max(np.abs(est._p - joseph)) <= 1e-12 * np.max(np.abs(joseph)), sensor
        assert np.array_equal(est._p, est._p.T)


def test_scalar_track_table_reproduces_the_track_exactly(default_run):
    track = default_run.scenario.track
    table = _TrackTable.of(track)
    assert table is not None
    rng = np.random.default_rng(5)
    xs = np.concatenate([rng.uniform(-20.0, track.length_m + 20.0, 2000),
                         track.breakpoints_m, [-0.0, 0.0, track.length_m]])
    for x in xs.tolist():
        assert table.lookup(x) == (track.curvature(x), track.cant_rad(x),
                                   track.curvature_gradient(x))


def test_track_table_refuses_objects_it_cannot_reproduce():
    class Straight:
        def curvature(self, x):
            return 0.0

    assert _TrackTable.of(Straight()) is None
    assert _TrackTable.of(None) is None


def test_steady_state_batch_matches_the_per_sample_steady_state_filter(default_run):
    """run_steady_state_batch (constant-gain recursion over the run) against the same filter
    fed sample by sample through process_many in mode steady_state."""
    scenario = default_run.scenario
    r, t = default_run.readings, default_run.truth.t_s
    n = 6000
    config = CreepForceEstimator(scenario.vehicle).config.with_changes(mode="steady_state")
    names = ["wheelset_gyro", "wheelset_accelerometer", "bogie_accelerometer",
             "suspension_lateral_deflection", "suspension_yaw_deflection"]
    rates = dict.fromkeys(names, scenario.sensors.rate_hz)

    def make():
        return CreepForceEstimator(scenario.vehicle, config, scenario.track, sensor_rates_hz=rates)

    batch = make().run_steady_state_batch(t[:n], r["odometry_chainage"][:n],
                                          r["odometry_speed"][:n], {s: r[s][:n] for s in names})
    ref, outs = make(), []
    for k in range(n):
        stamp = (float(t[k]), float(r["odometry_chainage"][k]), float(r["odometry_speed"][k]))
        ref.process_many({s: float(r[s][k]) for s in names[:2]}, *stamp)
        ref.process_many({names[2]: float(r[names[2]][k])}, *stamp)
        outs.append(ref.process_many({s: float(r[s][k]) for s in names[3:]}, *stamp))
    assert ref.resets == 0
    for name in ("lateral_force_n", "yaw_moment_nm", "creepage_lateral",
                 "creepage_longitudinal_left"):
        a = np.array([getattr(o, name) for o in outs])
        assert np.max(np.abs(getattr(batch, name) - a)) <= 1e-9 * np.max(np.abs(a)), name
    state = np.array([o.state for o in outs])
    assert np.max(np.abs(batch.state - state)) <= 1e-9 * np.max(np.abs(state), axis=0).max()
    nis_defl = np.array([o.nis for o in outs])  # the deflection message's two blocks
    assert np.allclose(batch.nis[:, 3:].sum(axis=1), nis_defl, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(batch.force_covariance[-1], outs[-1].force_covariance,
                               rtol=1e-12)
    assert ref.t_s == pytest.approx(float(t[n - 1]))


def test_steady_state_batch_refuses_what_it_cannot_represent(default_run):
    scenario = default_run.scenario
    r, t = default_run.readings, default_run.truth.t_s
    names = ["wheelset_gyro", "wheelset_accelerometer", "bogie_accelerometer",
             "suspension_lateral_deflection", "suspension_yaw_deflection"]
    sampled = CreepForceEstimator(scenario.vehicle, track=scenario.track)
    args = (t[:100], r["odometry_chainage"][:100], r["odometry_speed"][:100])
    with pytest.raises(ValueError, match="steady_state"):
        sampled.run_steady_state_batch(*args, {s: r[s][:100] for s in names})
    steady = CreepForceEstimator(scenario.vehicle, sampled.config.with_changes(
        mode="steady_state"), scenario.track)
    bad = {s: r[s][:100].copy() for s in names}
    bad["wheelset_gyro"][50] = math.nan
    with pytest.raises(ValueError, match="finite"):
        steady.run_steady_state_batch(*args, bad)
    with pytest.raises(ValueError, match="exactly"):
        steady.run_steady_state_batch(*args, {s: r[s][:100] for s in names[:3]})
