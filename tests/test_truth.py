"""The real vehicle is not the model: scenario keys ``truth``, ``track_database``, ``positioning``
(docs/interface.md "Scenario file"). The simulator gets the truth, the estimator and detector
the nominal vehicle and the database track, /train/position the positioning errors."""

from __future__ import annotations

import copy
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from rail_adhesion.physics.track import Track
from rail_adhesion.pipeline.engine import SimulationRun, detect, estimate, simulate
from rail_adhesion.pipeline.recording import position_columns
from rail_adhesion.scenario.loader import ScenarioError, scenario_from_dict

CONFIG = Path(__file__).resolve().parents[1] / "config"

SHORT = {
    "name": "truth_short",
    "seed": 3,
    "speed_mps": 30.0,
    "track": {
        "geo_origin": {"lat_deg": 52.765, "lon_deg": -1.23, "heading_deg": 90.0},
        "sections": [
            {"kind": "straight", "length_m": 150},
            {"kind": "transition", "length_m": 40},
            {"kind": "curve", "length_m": 150, "radius_m": 800, "cant_mm": 120,
             "direction": "right"},
            {"kind": "straight", "length_m": 60},
        ],
    },
    "adhesion": {"default": "dry", "patches": [{"start_m": 250, "end_m": 300,
                                                 "condition": "low"}]},
}


def build(d, base=CONFIG / "scenarios"):
    return scenario_from_dict(d, base_dir=base, source="s.yaml")


def with_keys(**extra):
    d = copy.deepcopy(SHORT)
    d.update(extra)
    return d


@pytest.mark.parametrize("extra, key", [
    ({"truth": {"creep_coefficient_scale": 0.0}}, "truth.creep_coefficient_scale"),
    ({"truth": {"creep_coefficient_scale": 1.6}}, "truth.creep_coefficient_scale"),
    ({"truth": {"vehicle": "no_such_vehicle.yaml"}}, "truth.vehicle"),
    ({"truth": {"vehicel": "vehicle.yaml"}}, "truth"),
    ({"track_database": {"radius_scale": 0.0}}, "track_database.radius_scale"),
    ({"track_database": {"radius_scale": "big"}}, "track_database.radius_scale"),
    ({"track_database": {"cant_offset_mm": 1000}}, "track_database.cant_offset_mm"),
    ({"track_database": {"chainage_offset_m": -150}}, "track_database.chainage_offset_m"),
    ({"positioning": {"odometry_scale_error": 0.5}}, "positioning.odometry_scale_error"),
    ({"positioning": {"gnss_noise_m": -1}}, "positioning.gnss_noise_m"),
    ({"positioning": {"gps": 3}}, "positioning"),
])
def test_bad_mismatch_values_name_the_key(extra, key):
    with pytest.raises(ScenarioError) as exc:
        build(with_keys(**extra))
    assert f"s.yaml: {key}" in str(exc.value)
    assert "\n" not in str(exc.value)


def test_bad_mismatch_value_exits_2_from_the_cli(tmp_path, capsys):
    from rail_adhesion.cli.main import main

    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(with_keys(truth={"creep_coefficient_scale": 2.0})))
    code = main(["run", str(path), "--out", str(tmp_path / "out"), "--engine", "offline"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2
    assert len(err) == 1 and "truth.creep_coefficient_scale" in err[0]


def test_absent_keys_mean_the_model_is_the_truth():
    s = build(SHORT)
    assert s.truth_vehicle is s.vehicle and s.database_track is s.track
    assert s.positioning.odometry_scale_error == 0.0 and not s.positioning.gnss


def test_creep_coefficient_scale_scales_every_kalker_coefficient():
    s = build(with_keys(truth={"creep_coefficient_scale": 0.6}))
    p, t = s.vehicle.patch, s.truth_vehicle.patch
    for name in ("c11", "c22", "c23", "c33", "f11_n", "f22_n", "f23_nm", "f33_nm2"):
        assert getattr(t, name) == pytest.approx(0.6 * getattr(p, name), rel=1e-12)
    assert (t.semi_axis_x_m, t.semi_axis_y_m) == (p.semi_axis_x_m, p.semi_axis_y_m)


def test_truth_vehicle_file_is_simulated(tmp_path):
    heavy = yaml.safe_load((CONFIG / "vehicle.yaml").read_text())
    heavy["wheelset"]["axle_load_n"] = 1.25 * 1.117e5
    (tmp_path / "heavy.yaml").write_text(yaml.safe_dump(heavy))
    d = with_keys(truth={"vehicle": "heavy.yaml"})
    d["vehicle"] = str(CONFIG / "vehicle.yaml")
    s = build(d, base=tmp_path)
    assert s.vehicle.axle_load_n == pytest.approx(1.117e5)
    assert s.truth_vehicle.axle_load_n == pytest.approx(1.25 * 1.117e5)
    run = simulate(s)
    # the simulated wheel loads are the truth vehicle's: N = (W/2)/cos δ0 on each wheel
    n_true = 0.5 * 1.25 * 1.117e5 / math.cos(s.truth_vehicle.contact_angle_rad)
    assert run.truth.normal_left_n[0] == pytest.approx(n_true, rel=1e-9)


def test_cant_offset_gives_the_estimator_a_database_10_mm_off():
    s = build(with_keys(track_database={"cant_offset_mm": 10}))
    x_curve = 270.0
    assert s.track.cant_height_m(x_curve) == pytest.approx(0.120)
    assert s.database_track.cant_height_m(x_curve) == pytest.approx(0.130)
    run = simulate(s)
    k = int(np.argmin(np.abs(run.truth.chainage_m - x_curve)))
    # the simulator rides the true cant: arcsin(0.120/1.5)
    assert run.truth.cant_rad[k] == pytest.approx(math.asin(0.120 / 1.5), rel=1e-9)
    # the position message (the database read at the odometry chainage) says 130 mm
    pos = position_columns(run, k, k + 1)
    assert float(pos["cant_rad"][0]) == pytest.approx(math.asin(0.130 / 1.5), abs=2e-5)
    # and the estimator's stage is built on the database track
    from rail_adhesion.pipeline.stages import EstimatorStage

    stage = EstimatorStage(s.vehicle, s.database_track)
    assert stage.estimator.track is s.database_track


def test_radius_scale_and_chainage_offset_move_the_stored_curve():
    s = build(with_keys(track_database={"radius_scale": 1.1, "chainage_offset_m": 12}))
    # true curve body 190–340 m; stored: 202–352 m with R = 880 m
    assert s.database_track.curvature(200.0) < 1.0 / 800 - 1e-9
    assert s.database_track.curvature(250.0) == pytest.approx(1.0 / 880)
    assert s.database_track.section_index(201.0) == 1   # still the transition
    assert s.database_track.length_m == pytest.approx(s.track.length_m)


def _positions(run):
    return position_columns(run), {"chainage_m": run.truth.chainage_m}


def test_positioning_errors_show_in_the_position_and_not_in_the_truth():
    base = build(dict(SHORT, sensors={"noise_scale": 0.0}))
    s = build(with_keys(sensors={"noise_scale": 0.0},
                        positioning={"odometry_scale_error": 0.01, "gnss_noise_m": 3.0}))
    run0, run = simulate(base), simulate(s)
    pos0, truth0 = _positions(run0)
    pos, truth = _positions(run)
    # truth unchanged, odometry 1 % long
    np.testing.assert_array_equal(truth["chainage_m"], truth0["chainage_m"])
    x = truth["chainage_m"]
    np.testing.assert_allclose(pos["chainage_m"], 1.01 * x, rtol=1e-12)
    np.testing.assert_allclose(pos["speed_mps"], 1.01 * 30.0, rtol=1e-12)
    # GNSS: the true position plus white noise of 3 m (1 sigma) in north and east
    lat0, lon0 = s.track.latlon(x)
    m_per_deg_lat = 6.3815e6 * math.pi / 180   # WGS84 meridian radius at 52.8° N
    north = (pos["latitude_deg"] - lat0) * m_per_deg_lat
    assert abs(np.mean(north)) < 0.2 and np.std(north) == pytest.approx(3.0, rel=0.1)
    east = (pos["longitude_deg"] - lon0) * 6.3914e6 * math.pi / 180 * math.cos(
        math.radians(52.765))
    assert np.std(east) == pytest.approx(3.0, rel=0.1)
    assert abs(np.corrcoef(north, east)[0, 1]) < 0.05
    # without positioning the fix is the database position at the odometry chainage
    np.testing.assert_allclose(pos0["latitude_deg"], base.track.latlon(x)[0], rtol=0,
                               atol=1e-12)


def _poisoned(s):
    """The scenario with its truth replaced by nonsense: nothing the train knows changes."""
    heavy = dataclasses.replace(s.truth_vehicle, axle_load_n=9.9e9, wheelset_mass_kg=1.0,
                                lateral_stiffness_npm=1.0)
    track = Track([dataclasses.replace(sec, radius_m=100.0, cant_mm=0.0)
                   if sec.kind == "curve" else sec for sec in s.track.sections])
    return dataclasses.replace(s, truth_vehicle=heavy, track=track)


def test_estimation_and_detection_never_read_the_truth():
    s = build(with_keys(truth={"creep_coefficient_scale": 0.7},
                        track_database={"cant_offset_mm": 10, "radius_scale": 1.05}))
    run = simulate(s)
    est = estimate(run)
    det = detect(run, est)
    poisoned = _poisoned(s)
    assert poisoned.database_track is s.database_track
    # same sensor readings, the truth swapped for nonsense
    fake = SimulationRun(poisoned, run.truth, run.readings, run.sensor_variances,
                         run.load_weigh)  # the load-weigh signal is a reading
    est2 = estimate(fake)
    det2 = detect(fake, est2)
    np.testing.assert_array_equal(est.lateral_force_n, est2.lateral_force_n)
    np.testing.assert_array_equal(est.yaw_moment_nm, est2.yaw_moment_nm)
    assert [repr(d) for d in det] == [repr(d) for d in det2]


def test_a_bag_carries_the_truth_vehicle_so_the_stored_scenario_loads(tmp_path):
    from rail_adhesion.io.bag import scenario_files
    from rail_adhesion.scenario.loader import load_scenario

    heavy = yaml.safe_load((CONFIG / "vehicle.yaml").read_text())
    heavy["wheelset"]["axle_load_n"] = 1.2e5
    src = tmp_path / "src"
    src.mkdir()
    (src / "heavy.yaml").write_text(yaml.safe_dump(heavy))
    (src / "s.yaml").write_text(yaml.safe_dump(with_keys(
        truth={"vehicle": "heavy.yaml", "creep_coefficient_scale": 0.9},
        track_database={"cant_offset_mm": 10})))
    s = load_scenario(src / "s.yaml")
    out = tmp_path / "bag_files"
    out.mkdir()
    for name, text in scenario_files(s).items():
        (out / name).write_text(text)
    restored = load_scenario(out / "scenario.yaml")
    assert restored.truth_vehicle.axle_load_n == pytest.approx(1.2e5)
    assert restored.database_track.cant_height_m(270.0) == pytest.approx(0.130)
    assert restored.vehicle.axle_load_n == pytest.approx(s.vehicle.axle_load_n)
