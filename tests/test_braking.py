"""Traction, braking and wheel slide (docs/physics.md §4.6): the scenario's speed profile, the
varying-speed simulator against hand calculations, limits and its interpreted loop."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from rail_adhesion.config import default_config_dir
from rail_adhesion.physics.speed_profile import ProfilePoint, SpeedProfile
from rail_adhesion.physics.track import AdhesionMap, Section, Track
from rail_adhesion.physics.vehicle import load_vehicle
from rail_adhesion.scenario.loader import ScenarioError, scenario_from_dict
from rail_adhesion.sim.dynamics import _Core
from rail_adhesion.sim.longitudinal import VaryingSpeedSimulator, simulator_for

RATE_HZ = 500.0


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle()


def _straight(length_m: float) -> Track:
    return Track([Section("straight", length_m)])


def _profile(*points) -> SpeedProfile:
    return SpeedProfile([ProfilePoint(*p) for p in points])


def _run(vehicle, track, condition, profile):
    sim = VaryingSpeedSimulator(vehicle, track, AdhesionMap(condition), profile,
                                rate_hz=RATE_HZ)
    return sim, sim.run()


# -- scenario key ----------------------------------------------------------------------------
def _default_dict() -> dict:
    d = yaml.safe_load((default_config_dir() / "scenarios" / "default.yaml").read_text())
    d.pop("speed_mps")
    return d


PROFILE = [{"chainage_m": 0, "speed_mps": 20}, {"chainage_m": 500, "speed_mps": 30},
           {"chainage_m": 900, "speed_mps": 0, "dwell_s": 10},
           {"chainage_m": 1100, "speed_mps": 20}]


def test_scenario_speed_profile_is_read_and_checked():
    base = default_config_dir() / "scenarios"
    sc = scenario_from_dict(dict(_default_dict(), speed_profile=PROFILE), base)
    assert sc.varying_speed and sc.speed_mps == 30.0
    assert sc.speed_profile.speed_at(900.0) == 0.0
    # the ideal driver: 500 m at mean 25 m/s, 400 m at mean 15 m/s, 10 s, 260 m at mean 10...
    # (the 20 m/s reached at 1100 m holds to the end at 1160 m)
    expected_s = 500 / 25 + 400 / 15 + 10 + 200 / 10 + 60 / 20
    assert sc.duration_s == pytest.approx(expected_s)
    cases = [
        (dict(_default_dict(), speed_profile=PROFILE, speed_mps=20), "speed_profile:"),
        (_default_dict(), "speed_mps: missing"),
        (dict(_default_dict(), speed_profile=[{"chainage_m": 0, "speed_mps": 20},
                                              {"chainage_m": 0, "speed_mps": 10}]),
         "speed_profile[1].chainage_m"),
        (dict(_default_dict(), speed_profile=[{"chainage_m": 0, "speed_mps": 20},
                                              {"chainage_m": 800, "speed_mps": 0}]),
         "speed_profile: the profile stops for good"),
    ]
    for d, key in cases:
        with pytest.raises(ScenarioError, match=f"x.yaml: {key}".replace("[", r"\[")):
            scenario_from_dict(d, base, "x.yaml")


def test_constant_speed_scenario_keeps_the_constant_simulator():
    d = yaml.safe_load((default_config_dir() / "scenarios" / "default.yaml").read_text())
    sc = scenario_from_dict(d, default_config_dir() / "scenarios")
    assert not sc.varying_speed
    assert type(simulator_for(sc)).__name__ == "Simulator"


# -- the kernel's parts against independent forms ----------------------------------------------
def test_kernel_profile_demand_is_the_speed_profile():
    from rail_adhesion.sim.longitudinal_kernel import profile_demand

    p = _profile((0, 12), (500, 35), (1500, 35), (1900, 0, 30), (2500, 20))
    pc = np.array([q.chainage_m for q in p.points])
    pv = np.array([q.speed_mps for q in p.points])
    for s in np.linspace(0.0, 2600.0, 53):
        v, a = profile_demand(s, pc, pv)
        assert v == pytest.approx(p.speed_at(s), abs=1e-9)
        assert a == pytest.approx(p.acceleration_at(s), abs=1e-12)
    # contract example: 35 m/s at 1500 m to a stop at 1900 m is a 1.53 m/s² brake
    assert profile_demand(1700.0, pc, pv)[1] == pytest.approx(-35.0**2 / 800.0)


def test_lateral_rhs_at_speed_matches_the_python_core(vehicle):
    from rail_adhesion.sim.rk4_kernel import N_DETAIL, contact_detail_at

    core = _Core(vehicle, 30.0)
    rng = np.random.default_rng(3)
    out = np.empty(N_DETAIL)
    for _ in range(20):
        x = rng.normal(0.0, [2e-3, 2e-2, 1e-3, 1e-2, 2e-3, 2e-2])
        v, xi = rng.uniform(0.5, 40.0), rng.uniform(-0.2, 0.2)
        kappa, a_nc, dvk, y_t, y_tp = rng.normal(0.0, [1e-3, 0.5, 1e-3, 1e-3, 1e-3])
        cond = int(rng.integers(0, 4))
        contact_detail_at(x, kappa, a_nc, dvk, y_t, y_tp, core.kernel_presets[cond],
                          core.kernel_constants, v, xi, out)
        deriv, cs = core.evaluate(tuple(x), kappa, a_nc, dvk, y_t, y_tp, cond, detail=True,
                                  speed_mps=v, creepage_x=xi)
        np.testing.assert_allclose(out[:6], deriv, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(out[6:], cs, rtol=1e-12, atol=1e-9)


def test_compiled_loop_equals_the_interpreted_loop(vehicle):
    """The first 0.3 s of a brake application on Low (slide and WSP within it), compiled and
    interpreted: the same numbers to rounding."""
    from rail_adhesion.sim import longitudinal_kernel as lk

    sim = VaryingSpeedSimulator(vehicle, _straight(600.0), AdhesionMap("low"),
                                _profile((0, 30), (400, 10)), rate_hz=RATE_HZ)
    table, x0 = sim._table(lk.TABLE_STEP_M)
    pts = sim.profile.points
    pc, pv, pd = (np.array([getattr(q, name) for q in pts], dtype=float)
                  for name in ("chainage_m", "speed_mps", "dwell_s"))
    lc = sim._constants()
    args = (table, x0, pc, pv, pd, sim._core.kernel_presets, sim._core.kernel_constants, lc)
    runs = []
    for fn in (lk.integrate_route, lk.integrate_route.py_func):
        z, mem = sim._initial()
        runs.append(fn(z, mem, 0.0, 150, *args))
    for a, b in zip(runs[0][:3], runs[1][:3], strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-12)
    assert runs[0][3] == runs[1][3] == 150


# -- physics against hand calculations ----------------------------------------------------------
def _polach_creepage(force_n, q_n, speed_mps, patch, k_a, k_s, mu0, a_ratio, b_spm):
    """Pure longitudinal creepage s at which the §2.1 Polach force equals ``force_n``, by
    bisection on the formula written out here (squared denominator)."""
    def force(s):
        mu = mu0 * ((1.0 - a_ratio) * math.exp(-b_spm * speed_mps * s) + a_ratio)
        eps = math.pi * patch.shear_modulus_pa * patch.semi_axis_x_m * patch.semi_axis_y_m \
            * patch.c11 * s / (4.0 * q_n * mu)
        return 2.0 * q_n * mu / math.pi * (k_a * eps / (1.0 + (k_a * eps) ** 2)
                                          + math.atan(k_s * eps))
    lo, hi = 0.0, 5e-3
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if force(mid) < force_n else (lo, mid)
    return 0.5 * (lo + hi)


def test_constant_braking_on_dry_settles_at_the_polach_creepage(vehicle):
    """1.0 m/s² from 30 to 10 m/s (v² linear over 400 m): the rails must give m_t·a + the Davis
    resistance, half per wheel, at the creepage the Polach law gives for that force."""
    sim, rec = _run(vehicle, _straight(600.0), "dry", _profile((0, 30), (400, 10)))
    lon = vehicle.longitudinal
    m_t = vehicle.wheelset_mass_kg + vehicle.suspended_mass_kg
    q = 0.5 * vehicle.axle_load_n / math.cos(vehicle.contact_angle_rad)   # N = (W/2)/cos δ0
    a_dem = (10.0**2 - 30.0**2) / (2.0 * 400.0)
    pick = np.flatnonzero((rec.chainage_m > 100.0) & (rec.chainage_m < 350.0))[::250]
    assert pick.size > 10
    for k in pick:
        v = rec.speed_mps[k]
        resistance = lon.davis_a_n + lon.davis_b_nspm * v + lon.davis_c_ns2pm2 * v * v
        need = m_t * a_dem + resistance                     # < 0: a braking force
        assert rec.longitudinal_force_n[k] == pytest.approx(need, rel=0.01)
        s = _polach_creepage(-0.5 * need, q, v, vehicle.patch, 1.0, 1.0, 0.55, 0.4, 0.6)
        assert rec.longitudinal_creepage[k] == pytest.approx(s, rel=0.02)
        assert rec.speed_mps[k] == pytest.approx(sim.profile.speed_at(rec.chainage_m[k]),
                                                 abs=0.1)
    assert not rec.wsp_active.any() and not rec.wheel_slide.any()


@pytest.fixture(scope="module")
def low_braking(vehicle):
    """1.0 m/s² demanded from 30 to 10 m/s on Low: more than the adhesion carries."""
    return _run(vehicle, _straight(900.0), "low", _profile((0, 30), (400, 10)))


def test_braking_above_adhesion_on_low_slides_and_wsp_cycles(vehicle, low_braking):
    """Demand 1.0 m/s² (≈ 11.7 kN) on Low (μ0 Q·2 ≈ 6.8 kN): the wheel slides, WSP releases
    in cycles of 0.2–1 s, and the train decelerates no faster than friction allows."""
    lon = vehicle.longitudinal
    sim, rec = low_braking
    assert rec.wheel_slide.any()
    releasing = (sim.extra["wsp_mode"] == 1.0).astype(int)
    assert np.array_equal(rec.wsp_active != 0, sim.extra["wsp_mode"] != 0.0)
    starts = np.flatnonzero(np.diff(releasing) == 1) + 1
    assert starts.size >= 3
    ends = np.flatnonzero(np.diff(releasing) == -1) + 1
    release_s = []
    for k in starts:
        later = ends[ends > k]
        if later.size:
            release_s.append((later[0] - k) / RATE_HZ)
    assert len(release_s) >= 3
    assert min(release_s) >= lon.wsp_min_release_s - 1.5 / RATE_HZ
    assert np.median(release_s) <= 1.0
    cycle_s = np.median(np.diff(starts)) / RATE_HZ
    assert 0.2 <= cycle_s <= 1.5
    braking = (rec.chainage_m > 50.0) & (rec.traction_demand_n < 0.0)
    m_t = vehicle.wheelset_mass_kg + vehicle.suspended_mass_kg
    mean_decel = -np.mean(rec.longitudinal_accel_mps2[braking])
    # friction μ0·(N_L + N_R) plus the largest resistance (at 30 m/s)
    friction_n = 0.06 * vehicle.axle_load_n / math.cos(vehicle.contact_angle_rad)
    resistance_n = lon.davis_a_n + 30.0 * lon.davis_b_nspm + 900.0 * lon.davis_c_ns2pm2
    assert 0.0 < mean_decel < (friction_n + resistance_n) / m_t
    # demanded 10 m/s at 400 m; on Low the train is still faster there
    k400 = int(np.searchsorted(rec.chainage_m, 400.0))
    assert rec.speed_mps[k400] > 12.0


def _capped_wheel_force(sx, phi, q, v, patch, k_a, k_s, mu0, a_ratio, b_spm):
    """(F_x, F_y) on a wheel at longitudinal creepage s_x (s_y = 0) and spin φ, written out
    from physics.md §2.1 and §2.5: the Polach force, the linear spin term −f23 φ, then the
    pair scaled back to μ(w)Q."""
    mu = mu0 * ((1.0 - a_ratio) * math.exp(-b_spm * v * abs(sx)) + a_ratio)
    eps = math.pi * patch.shear_modulus_pa * patch.semi_axis_x_m * patch.semi_axis_y_m \
        * patch.c11 * abs(sx) / (4.0 * q * mu)
    f = 2.0 * q * mu / math.pi * (k_a * eps / (1.0 + (k_a * eps) ** 2) + math.atan(k_s * eps))
    fx, fy = -math.copysign(f, sx), -patch.f23_nm * phi
    scale = min(1.0, mu * q / math.hypot(fx, fy))
    return fx * scale, fy * scale, -math.copysign(f, sx)


def test_sliding_force_on_low_is_shared_with_the_conicity_spin(vehicle, low_braking):
    """Why the simulated slide on Low carries half the pure-longitudinal Polach force
    (physics.md §4.6 "Sliding force"): on a coned tread each wheel spins at φ = ∓sin δ0/r0,
    the linear spin term f23 φ (≈ 6.2 kN) alone exceeds μQ (≈ 2.9 kN), so the friction limit
    of §2.5 scales the combined force with the spin's direction kept. Each sliding sample's
    F_x equals the hand computation from its own creepage and spin, and is ≈ 0.43 of the
    Polach force at that creepage."""
    _, rec = low_braking
    patch = vehicle.patch
    spin = math.sin(vehicle.contact_angle_rad) / vehicle.rolling_radius_m
    sliding = np.flatnonzero(rec.wheel_slide == 1)
    assert sliding.size > 50
    ratios = []
    for k in sliding[::10]:
        assert rec.creepage_y_left[k] == pytest.approx(0.0, abs=1e-6)   # a straight: no s_y
        assert rec.spin_left_per_m[k] == pytest.approx(-spin, rel=1e-3)
        assert rec.spin_right_per_m[k] == pytest.approx(spin, rel=1e-3)
        for side in ("left", "right"):
            sx = getattr(rec, f"creepage_x_{side}")[k]
            phi = getattr(rec, f"spin_{side}_per_m")[k]
            fx, fy, polach = _capped_wheel_force(sx, phi, getattr(rec, f"normal_{side}_n")[k],
                                                 rec.speed_mps[k], patch, 0.6, 0.2, 0.06,
                                                 0.4, 0.2)
            assert getattr(rec, f"force_x_{side}_n")[k] == pytest.approx(fx, rel=1e-3)
            assert getattr(rec, f"force_y_{side}_n")[k] == pytest.approx(fy, rel=1e-3)
            ratios.append(fx / polach)
    assert 0.38 < min(ratios) and max(ratios) < 0.48


def test_stop_and_restart_leaves_no_nan(vehicle):
    profile = _profile((0, 20), (300, 0, 3.0), (600, 20))
    _, rec = _run(vehicle, _straight(800.0), "dry", profile)
    for name in rec.__dataclass_fields__:
        assert np.isfinite(getattr(rec, name).astype(float)).all(), name
    standing = rec.speed_mps == 0.0
    assert standing.sum() >= 3.0 * RATE_HZ
    where = rec.chainage_m[standing]
    assert abs(where.mean() - 300.0) < 2.0            # stopped at the stop point
    assert np.all(np.diff(rec.chainage_m) >= 0.0)
    assert rec.chainage_m[-1] >= 800.0 - 0.1          # left again and reached the end
    assert rec.speed_mps[-1] == pytest.approx(20.0, abs=0.5)


# -- the pipeline with a speed profile ------------------------------------------------------------
STOP_SCENARIO = {
    "name": "stop_and_go", "seed": 3,
    "speed_profile": [{"chainage_m": 0, "speed_mps": 25}, {"chainage_m": 300, "speed_mps": 0,
                                                           "dwell_s": 4},
                      {"chainage_m": 600, "speed_mps": 20}],
    "track": {"sections": [{"kind": "straight", "length_m": 750}],
              "irregularity": {"kind": "psd", "level": "low"}},
}


@pytest.fixture(scope="module")
def stop_run(tmp_path_factory):
    from rail_adhesion.pipeline.engine import run_offline
    from rail_adhesion.pipeline.recording import record_pipeline

    scenario = scenario_from_dict(STOP_SCENARIO, default_config_dir() / "scenarios")
    result = run_offline(scenario)
    out = record_pipeline(tmp_path_factory.mktemp("stop") / "bag", result)
    return result, out


def test_stop_and_restart_through_the_pipeline_no_nan_no_false_alarm(stop_run):
    """Dry, a stop with a dwell and a departure: every estimate finite (held while the train
    stands), no low-adhesion event."""
    result, _ = stop_run
    est = result.estimates
    assert np.isfinite(est.lateral_force_n).all() and np.isfinite(est.yaw_moment_nm).all()
    assert np.isfinite(est.state).all()
    assert result.events == []


def test_longitudinal_topics_in_the_bag(stop_run):
    """/wheelset/tacho, /train/reference_speed, /vehicle/demand: one message per sample, the
    tachometer within its noise of the true ω, the demand the controller's."""
    from rail_adhesion.io.bag import BagReader

    result, out = stop_run
    truth, var = result.simulation.truth, result.simulation.sensor_variances
    got = {"/wheelset/tacho": [], "/train/reference_speed": [], "/vehicle/demand": []}
    for topic, _, msg in BagReader(out).messages(list(got)):
        got[topic].append(msg)
    assert all(len(v) == len(truth) for v in got.values())
    tacho = np.array([m.angular_velocity_radps for m in got["/wheelset/tacho"]])
    sigma = math.sqrt(var["axle_tacho"])
    assert got["/wheelset/tacho"][0].variance == pytest.approx(sigma**2)
    assert np.std(tacho - truth.angular_velocity_radps) == pytest.approx(sigma, rel=0.05)
    speed = np.array([m.speed_mps for m in got["/train/reference_speed"]])
    assert abs(np.mean(speed - truth.speed_mps)) < 0.1
    force = np.array([m.force_n for m in got["/vehicle/demand"]])
    np.testing.assert_array_equal(force, truth.traction_demand_n)
    assert (force < 0).any() and (force > 0).any()
    assert not any(m.wsp_active for m in got["/vehicle/demand"])


@pytest.mark.parametrize("change, needle", [
    ({"speed_mps": 20}, "speed_profile: give either speed_mps or speed_profile"),
    ({"speed_profile": [{"chainage_m": 0, "speed_mps": 0}]}, "speed_profile[0].speed_mps"),
])
def test_cli_bad_speed_profile_exit_2_one_line(tmp_path, change, needle):
    import subprocess

    from conftest import INSTALL_LIB

    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({**STOP_SCENARIO, **change}))
    result = subprocess.run([str(INSTALL_LIB / "rail-adhesion"), "run", str(path), "--out",
                             str(tmp_path / "out"), "--engine", "offline"],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 2, (result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], result.stderr


def test_fast_filter_matches_the_reference_cycle_at_varying_speed(stop_run):
    """Braking into a stop, the dwell and the departure (4 s either side): the compiled
    filter (cached discretisation) gives the numbers of the reference filter, which
    re-discretises the model at each stamp's speed (estimator.md §7.5b), to 1e-9 of each
    output's scale."""
    from test_estimator_speed_equivalence import REL_TOL, _compare, _feed, _stages

    from rail_adhesion.pipeline import engine

    result, _ = stop_run
    run = result.simulation
    fast, ref = _stages(run.scenario)
    standing = np.flatnonzero(run.truth.speed_mps == 0.0)
    lo, hi = standing[0] - int(4 * RATE_HZ), standing[-1] + int(4 * RATE_HZ)  # ±4 s
    groups = list(engine.sensor_messages(run))[lo:hi]
    worst = _compare(_feed(fast, groups), _feed(ref, groups))
    assert max(worst.values()) <= REL_TOL, worst


RAMP_SCENARIO = {
    "name": "ramp_into_a_curve_stop", "seed": 7,
    "speed_profile": [{"chainage_m": 0, "speed_mps": 8}, {"chainage_m": 8, "speed_mps": 8},
                      {"chainage_m": 35, "speed_mps": 0, "dwell_s": 0.5},
                      {"chainage_m": 41, "speed_mps": 3.5}],
    "track": {"sections": [{"kind": "straight", "length_m": 12},
                           {"kind": "transition", "length_m": 20},
                           {"kind": "curve", "length_m": 12, "radius_m": 600, "cant_mm": 100,
                            "direction": "right"}],
              "irregularity": {"kind": "psd", "level": "low"}},
}
FINE_STEPS = 10
#: the sensor-rate predict holds the inputs (a_nc = V²κ − gθ, Vκ, d(Vκ)/dt) at the interval's
#: midpoint: second order in a smooth ramp, first order only in an interval holding a kink of
#: κ(s) (a section boundary). Measured here: 5e-6 (F_y) and 1.5e-4 (M_z) of the run's largest
#: value; 1e-3 is 50 × below the 5 % force-accuracy target, so the discretisation is not what
#: limits the estimate at varying speed.
FINE_STEP_REL_TOL = 1e-3


@pytest.mark.slow
def test_filter_at_a_speed_ramp_matches_a_fine_step_reference():
    """Braking at 1.2 m/s² from 8 m/s through a transition into a canted curve, a stop with
    a dwell there and the departure: the lateral filter at the sensor rate against the same
    filter predicting in 10 × finer steps (nine reading-free stamps between two sensor stamps,
    the chainage and speed interpolated linearly), which resolves the inputs' change with
    speed and curvature inside each interval. Their F̂_y, M̂_z differ by at most 1e-3 of the
    run's largest (FINE_STEP_REL_TOL), and not by nothing (the reference does step finer)."""
    from rail_adhesion.estimation.estimator import CreepForceEstimator
    from rail_adhesion.estimation.model import SENSOR_BLOCKS
    from rail_adhesion.estimation.settings import load_estimator_config
    from rail_adhesion.pipeline import engine

    scenario = scenario_from_dict(RAMP_SCENARIO, default_config_dir() / "scenarios")
    rate_hz = scenario.sensors.rate_hz
    run = engine.simulate(scenario)
    assert (run.truth.speed_mps == 0.0).sum() >= 0.4 * rate_hz      # it stood in the curve
    assert run.truth.segment[run.truth.speed_mps == 0.0].min() == 2
    r, t = run.readings, run.truth.t_s
    x, v = r["odometry_chainage"], r["odometry_speed"]
    # the response bank is the detector's input, not the filter under test
    config = load_estimator_config().with_changes(response_bank={"enabled": False})
    rates = {name: rate_hz for name in SENSOR_BLOCKS if name != "lateral_pseudo"}
    coarse, fine = (CreepForceEstimator(scenario.vehicle, config, scenario.track,
                                        sensor_rates_hz=rates) for _ in range(2))
    out = []
    for k in range(len(t)):
        if k > 0:
            for j in range(1, FINE_STEPS):
                f = j / FINE_STEPS
                fine.process_stamp([{}], t[k - 1] + f * (t[k] - t[k - 1]),
                                   x[k - 1] + f * (x[k] - x[k - 1]),
                                   v[k - 1] + f * (v[k] - v[k - 1]))
        msgs = [{name: float(r[name][k]) for name in group}
                for group in CreepForceEstimator.STAMP_GROUPS]
        a, b = (e.process_stamp(msgs, t[k], x[k], v[k]) for e in (coarse, fine))
        out.append((a.lateral_force_n, a.yaw_moment_nm, b.lateral_force_n, b.yaw_moment_nm))
    out = np.array(out)
    assert np.isfinite(out).all()
    for i in (0, 1):
        diff = np.max(np.abs(out[:, i] - out[:, i + 2]))
        scale = np.max(np.abs(out[:, i + 2]))
        assert 0.0 < diff <= FINE_STEP_REL_TOL * scale, (i, diff, scale)


def test_longitudinal_sensors_are_optional_in_a_noise_file(tmp_path):
    from rail_adhesion.physics.vehicle import load_sensor_noise
    from rail_adhesion.sim.sensors import SensorSuite

    d = yaml.safe_load((default_config_dir() / "sensors.yaml").read_text())
    del d["sensors"]["axle_tacho"], d["sensors"]["reference_speed"]
    path = tmp_path / "old_sensors.yaml"
    path.write_text(yaml.safe_dump(d))
    noise = load_sensor_noise(path)
    assert "axle_tacho" not in noise
    suite = SensorSuite(noise, 500.0, 1.0, seed=1)
    assert suite.longitudinal_specs["axle_tacho"].white_std == 0.0


def test_longitudinal_force_and_creepage_from_tacho_and_reference_speed(vehicle):
    """Braking at 1.0 m/s² on Dry: F̂_x from the reference speed (m_t â + R) against the
    simulated rails' force, with the packaged sensor noise; ξ̂ from the tachometer against the
    true creepage with noise-free sensors (a reference-speed bias of 0.02 m/s alone would be
    1e-3 of creepage, more than the braking creepage itself)."""
    from rail_adhesion.estimation.longitudinal import LongitudinalEstimator
    from rail_adhesion.physics.vehicle import load_sensor_noise
    from rail_adhesion.sim.sensors import SensorSuite

    _, rec = _run(vehicle, _straight(600.0), "dry", _profile((0, 30), (400, 10)))
    steady = (rec.chainage_m > 150.0) & (rec.chainage_m < 350.0)
    for scale in (1.0, 0.0):
        suite = SensorSuite(load_sensor_noise(), RATE_HZ, scale, seed=5)
        meas = suite.measure_longitudinal(rec)
        var = max(suite.longitudinal_specs["reference_speed"].white_std ** 2, 1e-6)
        est = LongitudinalEstimator(vehicle, var, 1.0 / RATE_HZ)
        out = [est.update(v, w) for v, w in zip(meas["reference_speed"], meas["axle_tacho"],
                                                 strict=True)]
        force = np.array([o.force_n for o in out])[steady]
        truth = rec.longitudinal_force_n[steady]
        assert abs(np.mean(force - truth)) < 0.02 * abs(np.mean(truth))
        assert np.sqrt(np.mean((force - truth) ** 2)) < 0.1 * abs(np.mean(truth))
        if scale == 0.0:
            xi = np.array([o.creepage for o in out])[steady]
            np.testing.assert_allclose(xi, rec.longitudinal_creepage[steady], rtol=0.01)


def _replayed_forces(bag, out, capsys, *topics):
    """(stderr, F_x, F_y) of an offline replay of ``bag`` with ``--topics topics``."""
    from rail_adhesion.cli.main import main
    from rail_adhesion.io.bag import BagReader

    code = main(["replay", str(bag), "--out", str(out), "--engine", "offline",
                 "--topics", *topics])
    err = capsys.readouterr().err
    assert code == 0, err[-2000:]
    msgs = [m for _, _, m in BagReader(out).messages(["/adhesion/creep_forces"])]
    return (err, np.array([m.longitudinal_force_n for m in msgs]),
            np.array([m.lateral_force_n for m in msgs]))


SENSORS = ["/train/position", "/wheelset/imu", "/bogie/imu", "/suspension/deflection",
           "/vehicle/axle_load"]
LONGITUDINAL = ["/wheelset/tacho", "/train/reference_speed", "/vehicle/demand"]


def test_replay_topics_name_the_longitudinal_topics(stop_run, tmp_path, capsys):
    """`replay --topics` takes the longitudinal topics: all three give the run's longitudinal
    estimate (the ground truth and the fix feed no estimate); one of them alone gives none,
    says so in a note, and leaves the lateral estimate as it was."""
    from rail_adhesion.estimation.longitudinal import LongitudinalOutput

    result, bag = stop_run
    err, fx, fy = _replayed_forces(bag, tmp_path / "all", capsys, *SENSORS, *LONGITUDINAL)
    assert "longitudinal" not in err
    force_column = LongitudinalOutput._fields.index("force_n")
    np.testing.assert_array_equal(fx, result.estimates.longitudinal[:, force_column])
    np.testing.assert_array_equal(fy, result.estimates.lateral_force_n)
    err, fx_part, fy_part = _replayed_forces(bag, tmp_path / "tacho", capsys, *SENSORS,
                                             "/wheelset/tacho")
    assert ("note: without /train/reference_speed, /vehicle/demand: no longitudinal "
            "estimate") in err
    assert np.isnan(fx_part).all()
    np.testing.assert_array_equal(fy_part, fy)


def test_replay_on_the_onboard_track_needs_the_bogie_imu_among_topics(stop_run, tmp_path,
                                                                        capsys):
    """Without /bogie/imu among --topics the on-board track cannot be built: one line, exit 2,
    on either engine (checked before any node starts)."""
    from rail_adhesion.cli.main import main

    _, bag = stop_run
    topics = ["/train/position", "/wheelset/imu", "/suspension/deflection"]
    for engine in ("offline", "ros"):
        out = tmp_path / engine
        code = main(["replay", str(bag), "--out", str(out), "--engine", engine,
                     "--no-track-database", "--topics", *topics])
        err = capsys.readouterr().err
        assert code == 2, err[-600:]
        lines = [x for x in err.splitlines() if x.strip()]
        assert len(lines) == 1 and "Traceback" not in err
        assert "--no-track-database: the on-board track needs /train/position and /bogie/imu" \
            in lines[0]
        assert not out.exists()
