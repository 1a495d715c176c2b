"""The load-weigh signal /vehicle/axle_load (docs/estimator.md §7.10): the simulator's reading
against the true load and its stated error, the model's load-dependent terms, and the force
error of an estimator on a heavier real vehicle with and without it."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from rail_adhesion.estimation.load_weigh import vehicle_with_load
from rail_adhesion.io.bag import BagReader
from rail_adhesion.pipeline.engine import estimate, simulate
from rail_adhesion.pipeline.recording import record_simulation
from rail_adhesion.pipeline.stages import EstimatorStage
from rail_adhesion.scenario.loader import scenario_from_dict
from rail_adhesion.sim.sensors import load_weigh

CONFIG = Path(__file__).resolve().parents[1] / "config"
NOMINAL_LOAD_N = 1.117e5  # config/vehicle.yaml
HEAVIER = 1.15


def _scenario(tmp_path: Path, seed: int = 1):
    heavy = yaml.safe_load((CONFIG / "vehicle.yaml").read_text())
    heavy["wheelset"]["axle_load_n"] = HEAVIER * NOMINAL_LOAD_N
    (tmp_path / "heavy.yaml").write_text(yaml.safe_dump(heavy))
    return scenario_from_dict({
        "name": "heavier_truth", "seed": seed, "speed_mps": 30.0,
        "vehicle": str(CONFIG / "vehicle.yaml"), "truth": {"vehicle": "heavy.yaml"},
        "track": {"sections": [
            {"kind": "straight", "length_m": 600}, {"kind": "transition", "length_m": 60},
            {"kind": "curve", "length_m": 300, "radius_m": 800, "cant_mm": 100,
             "direction": "right"},
            {"kind": "straight", "length_m": 50}]},
        "adhesion": {"default": "dry"}}, tmp_path)


def test_reading_is_the_true_load_within_the_stated_error(tmp_path):
    spec = yaml.safe_load((CONFIG / "sensors.yaml").read_text())["load_weigh"]
    s = _scenario(tmp_path)
    errors = np.array([load_weigh(dataclasses.replace(s, seed=k)).load_n
                       / (HEAVIER * NOMINAL_LOAD_N) - 1.0 for k in range(400)])
    # the truth vehicle's load, not the nominal one, with σ = relative_std (3 %)
    assert abs(errors.mean()) < 4 * spec["relative_std"] / math.sqrt(errors.size)
    assert errors.std() == pytest.approx(spec["relative_std"], rel=0.15)
    lw = load_weigh(s)
    assert lw.variance_n2 == pytest.approx((spec["relative_std"] * NOMINAL_LOAD_N) ** 2)
    assert lw.every == round(500 / spec["rate_hz"])  # the scenario's 500 Hz sensors


def test_measured_load_is_payload_on_the_suspended_mass():
    v = scenario_from_dict({"name": "n", "speed_mps": 20.0, "track": {"sections": [
        {"kind": "straight", "length_m": 10}]}}, ".").vehicle
    heavier = vehicle_with_load(v, 1.2 * v.axle_load_n)
    g = v.gravity_mps2
    assert heavier.axle_load_n == pytest.approx(1.2 * v.axle_load_n)
    assert heavier.suspended_mass_kg == pytest.approx(v.suspended_mass_kg
                                                      + 0.2 * v.axle_load_n / g)
    # K_gy = Wλ/a follows the load (§4.3)
    assert heavier.gravitational_stiffness_npm == pytest.approx(
        1.2 * v.gravitational_stiffness_npm)
    assert heavier.wheelset_mass_kg == v.wheelset_mass_kg
    # a failed transducer (twice the nominal load) is not believed
    assert vehicle_with_load(v, 2.0 * v.axle_load_n) is v
    assert vehicle_with_load(v, None) is v


def test_a_reading_after_the_first_sample_does_not_change_the_model():
    s = scenario_from_dict({"name": "n", "speed_mps": 20.0, "track": {"sections": [
        {"kind": "straight", "length_m": 10}]}}, ".")
    stage = EstimatorStage(s.vehicle, s.track)
    assert stage.set_axle_load(1.1 * s.vehicle.axle_load_n)
    model = stage.estimator
    assert model.vehicle.axle_load_n == pytest.approx(1.1 * s.vehicle.axle_load_n)
    stage.applied["/wheelset/imu"] = 1  # as after the first sensor reading
    assert not stage.set_axle_load(1.2 * s.vehicle.axle_load_n)
    assert stage.estimator is model


def test_heavier_vehicle_force_error_drops_with_the_load_weigh_signal(tmp_path):
    run = simulate(_scenario(tmp_path))
    tr = run.truth
    body = (tr.segment == 2) & (tr.chainage_m > 710.0) & (tr.flange_force_n == 0)
    rms = {}
    for name, lw in (("load_weigh", run.load_weigh), ("nominal", None)):
        est = estimate(dataclasses.replace(run, load_weigh=lw))
        rms[name] = math.sqrt(float(np.mean(
            (est.lateral_force_n[body] - tr.lateral_force_n[body]) ** 2)))
    rms_true = math.sqrt(float(np.mean(tr.lateral_force_n[body] ** 2)))
    # the nominal model misses the payload's inertia in the curve, ≈ 0.15 W/g · a_nc
    assert rms["nominal"] > 0.04 * rms_true
    assert rms["load_weigh"] < 0.5 * rms["nominal"]
    assert rms["load_weigh"] < 0.02 * rms_true


def test_the_bag_holds_a_load_reading_a_second(tmp_path):
    run = simulate(_scenario(tmp_path))
    record_simulation(tmp_path / "bag", run)
    reader = BagReader(tmp_path / "bag")
    assert reader.topics["/vehicle/axle_load"] == "rail_adhesion_msgs/msg/AxleLoad"
    duration_s = float(run.truth.t_s[-1])
    assert reader.message_counts["/vehicle/axle_load"] == math.floor(duration_s) + 1
