"""The fast filter (the compiled per-stamp step) gives the numbers of the reference filter.

The reference (``backend: filterpy``, :mod:`rail_adhesion.estimation.filter`) runs the textbook
cycle on filterpy's KalmanFilter (docs/estimator.md §7.5b: predict x̃ ← Φ̃x̃ + Γ̃u, P̃ ← Φ̃P̃Φ̃ᵀ + Q̃_d;
scalar Joseph-form updates (I − Kc̃)P̃(I − Kc̃)ᵀ + R_d KKᵀ with P̃ symmetrised after each). Both
run the same pipeline stage on a simulator run of the default scenario, and on streams with
outliers, NaN readings, dropouts, late readings and divergence resets, and must agree to 1e-9
of each output's scale (1e-8 through resets); counters and flags exactly.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rail_adhesion.config import default_config_dir
from rail_adhesion.estimation.estimator import CreepForceEstimator
from rail_adhesion.estimation.settings import load_estimator_config
from rail_adhesion.estimation.track_inputs import TrackLookup
from rail_adhesion.pipeline import engine
from rail_adhesion.pipeline.stages import EstimatorStage
from rail_adhesion.scenario.loader import load_scenario

REL_TOL = 1e-9
#: With divergence resets the filter restarts from P0 several times; in those transients the
#: state is ~10× more sensitive to the last-bit differences of the two algebraically equal
#: updates (the Joseph form and P − ggᵀ already differ by ~1e-10 on the forces in steady running).
REL_TOL_FAULTS = 1e-8


ARRAY_FIELDS = ("force_covariance", "state", "state_variance", "innovation")
FLOAT_FIELDS = ("lateral_force_n", "yaw_moment_nm", "creepage_lateral",
                "creepage_longitudinal_left", "nis")
EXACT_FIELDS = ("t_s", "chainage_m", "sensor", "nis_dof", "covariance_repairs", "calibrated",
                "rejected_updates", "nonfinite_readings", "resets", "reset")


@pytest.fixture(scope="module")
def default_run():
    scenario = load_scenario(default_config_dir() / "scenarios" / "default.yaml")
    return engine.simulate(scenario)


def _stages(scenario, mode="sampled_data"):
    """Stages with the fast filter and with the reference filter."""
    config = load_estimator_config().with_changes(mode=mode)
    fast = EstimatorStage(scenario.vehicle, scenario.track, config, scenario.sensors.rate_hz)
    ref = EstimatorStage(scenario.vehicle, scenario.track, config.with_changes(
        backend="filterpy"), scenario.sensors.rate_hz)
    assert type(fast.estimator.filter).__name__ == "FastFilter"
    assert type(ref.estimator.filter).__name__ == "ReferenceFilter"
    return fast, ref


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


def test_fast_filter_matches_reference_on_the_default_scenario(default_run):
    fast, ref = _stages(default_run.scenario)
    groups = list(engine.sensor_messages(default_run))
    fast_outs, ref_outs = _feed(fast, groups), _feed(ref, groups)
    worst = _compare(fast_outs, ref_outs)
    assert all(v != 0.0 for v in fast_outs[-1].sensor_offsets.values())  # auto-zero at work
    print("worst relative difference per field:", worst)
    assert max(worst.values()) <= REL_TOL, worst


def _faulty_stream(default_run, n, seed):
    """(stamp, messages) of a stream with outliers (gate refusals, ungated release), NaN
    readings, a late reading every 1000 samples, a 0.2 s dropout of every sensor (split
    predict) and a run of wild readings that trips the divergence reset."""
    r = default_run.readings
    t = default_run.truth.t_s
    rng = np.random.default_rng(seed)
    for k in range(n):
        if 2000 <= k < 2100:
            continue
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
        yield stamp, [imu, {"bogie_accelerometer": float(r["bogie_accelerometer"][k])}, defl]
        if k % 1000 == 999:
            yield (stamp[0] - 0.01, *stamp[1:]), [imu]


@pytest.mark.parametrize(("mode", "seed"), [("sampled_data", 3), ("sampled_data", 8),
                                            ("steady_state", 5)])
def test_fast_filter_matches_reference_through_refusals_and_resets(default_run, mode, seed):
    """The faulty stream fed to ``process_many`` directly: the fast filter books refusals,
    releases, non-finite and late readings and divergence resets exactly as the reference."""
    fast_stage, ref_stage = _stages(default_run.scenario, mode)
    fast, ref = fast_stage.estimator, ref_stage.estimator
    fast_outs, ref_outs = [], []
    for stamp, calls in _faulty_stream(default_run, 9000, seed):
        for readings in calls:
            for est, outs in ((fast, fast_outs), (ref, ref_outs)):
                out = est.process_many(readings, *stamp)
                if out is not None:
                    outs.append(out)
    last = ref_outs[-1]
    assert last.nonfinite_readings > 0 and last.resets > 0
    assert last.rejected_updates > 0 or mode == "steady_state"  # steady_state has no gate
    assert fast.late_measurements == ref.late_measurements == 9
    worst = _compare(fast_outs, ref_outs)
    print("worst relative difference per field:", worst)
    assert max(worst.values()) <= REL_TOL_FAULTS, worst


def test_rank_one_update_equals_joseph_form():
    """P − g gᵀ (g = Pcᵀ/√s) against (I − Kc)P(I − Kc)ᵀ + R KKᵀ, K = Pcᵀ/s, on random
    well-scaled covariances; and the update leaves P exactly symmetric."""
    from rail_adhesion.physics.vehicle import load_vehicle

    rng = np.random.default_rng(11)
    est = CreepForceEstimator(load_vehicle())
    n = est.model.n_state
    for sensor in est.sensors:
        if sensor == "lateral_pseudo":
            continue
        a = rng.standard_normal((n, n))
        p = a @ a.T + 0.1 * np.eye(n)
        est.reset()
        est.filter.install(np.zeros(n), p)
        est.filter.released[est.sensors.index(sensor)] = True  # ungated: any reading applies
        h = est.model.blocks[sensor].c * est.model.scales
        r = est.filter.blocks.r[est.sensors.index(sensor)]
        assert est.update(sensor, 1e-3, est.inputs_at(0.0, 30.0)).nis_dof == 1
        k = p @ h / (h @ p @ h + r)
        ikh = np.eye(n) - np.outer(k, h)
        joseph = ikh @ p @ ikh.T + r * np.outer(k, k)
        assert np.max(np.abs(est.filter.p - joseph)) <= 1e-12 * np.max(np.abs(joseph)), sensor
        assert np.array_equal(est.filter.p, est.filter.p.T)


def test_track_lookup_reproduces_the_track_exactly(default_run):
    """One chainage at a time and over an array, the numbers of Track itself."""
    track = default_run.scenario.track
    table = TrackLookup.of(track)
    assert table is not None
    rng = np.random.default_rng(5)
    xs = np.concatenate([rng.uniform(-20.0, track.length_m + 20.0, 2000),
                         track.breakpoints_m, [-0.0, 0.0, track.length_m]])
    for x in xs.tolist():
        assert table.lookup(x) == (track.curvature(x), track.cant_rad(x),
                                   track.curvature_gradient(x))
    many = table.lookup_many(xs)
    for got, want in zip(many, (track.curvature(xs), track.cant_rad(xs),
                                track.curvature_gradient(xs)), strict=True):
        assert np.array_equal(got, want)


def test_track_lookup_refuses_objects_it_cannot_reproduce():
    class Straight:
        def curvature(self, x):
            return 0.0

    assert TrackLookup.of(Straight()) is None
    assert TrackLookup.of(None) is None


NAMES = ["wheelset_gyro", "wheelset_accelerometer", "bogie_accelerometer",
         "suspension_lateral_deflection", "suspension_yaw_deflection"]


def test_steady_state_batch_equals_the_per_sample_steady_state_filter(default_run):
    """run_batch in mode steady_state (the compiled step over the run) against the same
    filter fed sample by sample through process_many: the same numbers."""
    scenario = default_run.scenario
    r, t = default_run.readings, default_run.truth.t_s
    n = 6000
    config = load_estimator_config().with_changes(mode="steady_state")
    rates = dict.fromkeys(NAMES, scenario.sensors.rate_hz)

    def make():
        return CreepForceEstimator(scenario.vehicle, config, scenario.track, sensor_rates_hz=rates)

    batch = make().run_batch(t[:n], r["odometry_chainage"][:n], r["odometry_speed"][:n],
                             {s: r[s][:n] for s in NAMES})
    ref, outs = make(), []
    for k in range(n):
        stamp = (float(t[k]), float(r["odometry_chainage"][k]), float(r["odometry_speed"][k]))
        ref.process_many({s: float(r[s][k]) for s in NAMES[:2]}, *stamp)
        ref.process_many({NAMES[2]: float(r[NAMES[2]][k])}, *stamp)
        outs.append(ref.process_many({s: float(r[s][k]) for s in NAMES[3:]}, *stamp))
    for name in ("lateral_force_n", "yaw_moment_nm", "creepage_lateral",
                 "creepage_longitudinal_left"):
        assert np.array_equal(getattr(batch, name), [getattr(o, name) for o in outs]), name
    assert np.array_equal(batch.state, [o.state for o in outs])
    assert np.array_equal(batch.nis[:, 3:].sum(axis=1), [o.nis for o in outs])
    assert np.array_equal(batch.force_covariance[-1], outs[-1].force_covariance)
    assert ref.t_s == pytest.approx(float(t[n - 1]))


def test_batch_refuses_what_it_cannot_represent(default_run):
    scenario = default_run.scenario
    r, t = default_run.readings, default_run.truth.t_s
    args = (t[:100], r["odometry_chainage"][:100], r["odometry_speed"][:100])
    reference = CreepForceEstimator(scenario.vehicle, load_estimator_config().with_changes(
        backend="filterpy"), scenario.track)
    with pytest.raises(ValueError, match="backend"):
        reference.run_batch(*args, {s: r[s][:100] for s in NAMES})
    fast = CreepForceEstimator(scenario.vehicle, track=scenario.track)
    bad = {s: r[s][:100].copy() for s in NAMES}
    bad["wheelset_gyro"][50] = math.nan
    with pytest.raises(ValueError, match="finite"):
        fast.run_batch(*args, bad)
    with pytest.raises(ValueError, match="exactly"):
        fast.run_batch(*args, {s: r[s][:100] for s in NAMES[:3]})
    irregular = t[:100].copy()
    irregular[40:] += 1e-3
    with pytest.raises(ValueError, match="uniform"):
        fast.run_batch(irregular, *args[1:], {s: r[s][:100] for s in NAMES})
