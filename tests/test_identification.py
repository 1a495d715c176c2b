"""On-line identification of the primary suspension (docs/estimator.md §7.12): the identified
stiffness against the truth vehicle's (a vehicle file ×1.2 and ×0.8), its stated uncertainty
on synthetic readings with a known slope, the force error with and without the identified
model, and the message and batch paths changing the model at the same stamp."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

import rail_adhesion.pipeline.stages as stages
from rail_adhesion.config import ConfigError
from rail_adhesion.estimation.identification import (
    IdentificationConfig,
    SuspensionIdentifier,
    load_identification_config,
)
from rail_adhesion.pipeline.engine import (
    _estimate_batch,
    _estimator_stage,
    estimate,
    measured_vehicle,
    simulate,
)
from rail_adhesion.scenario.loader import scenario_from_dict

CONFIG = Path(__file__).resolve().parents[1] / "config"
NOMINAL_LATERAL_NPM = 7.5e6  # config/vehicle.yaml k_y
NOMINAL_LONGITUDINAL_NPM = 7.25e6  # config/vehicle.yaml k_x
TRANSITION = {"kind": "transition", "length_m": 60}


def _curve(direction: str) -> dict:
    return {"kind": "curve", "length_m": 300, "radius_m": 800, "cant_mm": 100,
            "direction": direction}


def _scenario(tmp_path: Path, scale: float, curves: int = 1, seed: int = 1):
    """A 30 m/s Dry run whose real vehicle has both primary spring rates × ``scale``."""
    vehicle = yaml.safe_load((CONFIG / "vehicle.yaml").read_text())
    for key in ("lateral_stiffness_npm", "longitudinal_stiffness_npm"):
        vehicle["suspension"][key] = float(vehicle["suspension"][key]) * scale
    (tmp_path / "stiff.yaml").write_text(yaml.safe_dump(vehicle))
    sections = [{"kind": "straight", "length_m": 600}]
    for i in range(curves):
        sections += [TRANSITION, _curve("right" if i % 2 == 0 else "left"), TRANSITION,
                     {"kind": "straight", "length_m": 100}]
    return scenario_from_dict({
        "name": "stiffer_truth", "seed": seed, "speed_mps": 30.0,
        "vehicle": str(CONFIG / "vehicle.yaml"), "truth": {"vehicle": "stiff.yaml"},
        "track": {"sections": sections}, "adhesion": {"default": "dry"}}, tmp_path)


def _identifier(run) -> SuspensionIdentifier:
    vehicle = measured_vehicle(run)
    mass_std = (math.sqrt(run.load_weigh.variance_n2) / vehicle.gravity_mps2
                / vehicle.suspended_mass_kg)
    return SuspensionIdentifier(vehicle, IdentificationConfig(), NOMINAL_LATERAL_NPM, mass_std)


@pytest.mark.parametrize("scale", [1.2, 0.8])
def test_identified_stiffness_converges_to_the_truth_within_its_two_sigma(tmp_path, scale):
    s = _scenario(tmp_path, scale)
    run = simulate(s)
    r = run.readings
    ident = _identifier(run)
    ident.feed(run.truth.t_s, r["bogie_accelerometer"], r["suspension_lateral_deflection"],
               r["odometry_speed"])
    got = ident.identification()
    # the truth from the files: k_y × scale over the real M_s = W/g − m_w (config/vehicle.yaml)
    true_mass_kg = 1.117e5 / 9.81 - 1650.0
    true_ratio = scale * NOMINAL_LATERAL_NPM / true_mass_kg
    assert abs(got.ratio_per_s2 - true_ratio) < 2.0 * got.ratio_std_per_s2
    assert got.ratio_std_per_s2 < 0.005 * true_ratio  # one curve fixes it to < 0.5 %
    assert abs(got.lateral_scale - scale) < 2.0 * got.lateral_scale_std
    assert got.lateral_scale_std < 0.05  # the load-weigh reading's 3 % dominates
    assert got.yaw_scale == got.lateral_scale and got.usable


def test_synthetic_slope_and_offsets_within_the_stated_uncertainty():
    """z3 = (k/M)(z4 − b4) + b3 + noise, z4 a curve's deflection plus noise: the slope is
    recovered whatever the offsets, and the stated 1σ covers it as often as a 1σ should."""
    rate_hz, ratio = 500.0, 800.0
    t = np.arange(0.0, 60.0, 1.0 / rate_hz)
    deflection = 6.0e-4 * np.clip((t - 20.0) / 2.0, 0.0, 1.0) * (t < 45.0)  # in a curve, out
    inside, z_scores = 0, []
    vehicle = type("V", (), {"suspended_mass_kg": 1e4, "lateral_damping_nspm": 0.0,
                             "lateral_stiffness_npm": ratio * 1e4})()
    for seed in range(200):
        rng = np.random.default_rng(seed)
        z4 = deflection + 5e-5 + rng.normal(0.0, 2e-5, t.size)
        z3 = ratio * deflection + 0.02 + rng.normal(0.0, 2.5e-2, t.size)
        ident = SuspensionIdentifier(vehicle, IdentificationConfig())
        ident.feed(t, z3, z4, np.full(t.size, 30.0))
        got = ident.identification()
        z_scores.append((got.ratio_per_s2 - ratio) / got.ratio_std_per_s2)
        inside += abs(z_scores[-1]) < 1.0
    assert 0.6 < inside / 200 < 0.76  # 68 % for a calibrated 1σ
    assert abs(float(np.mean(z_scores))) < 0.25  # no bias from the deflection's noise


def test_straight_track_alone_identifies_nothing_and_keeps_the_model(tmp_path):
    s = scenario_from_dict({
        "name": "straight", "seed": 1, "speed_mps": 30.0, "vehicle": str(CONFIG / "vehicle.yaml"),
        "track": {"sections": [{"kind": "straight", "length_m": 600}]},
        "adhesion": {"default": "dry"}}, tmp_path)
    run = simulate(s)
    stage = _estimator_stage(run, None)
    assert _estimate_batch(run, stage) is not None
    r = run.readings
    ident = _identifier(run)
    ident.feed(run.truth.t_s, r["bogie_accelerometer"], r["suspension_lateral_deflection"],
               r["odometry_speed"])
    assert not ident.identification().usable
    assert stage.identification.switched_at_s is None


def _curve_body_errors(run, record, lo_m: float, hi_m: float) -> tuple[float, float]:
    tr = run.truth
    body = (tr.chainage_m > lo_m) & (tr.chainage_m < hi_m) & (tr.flange_force_n == 0)
    out = []
    for est, true in ((record.lateral_force_n, tr.lateral_force_n),
                      (record.yaw_moment_nm, tr.yaw_moment_nm)):
        out.append(math.sqrt(float(np.mean((est[body] - true[body]) ** 2)))
                   / math.sqrt(float(np.mean(true[body] ** 2))))
    return out[0], out[1]


@pytest.mark.parametrize("scale", [1.2, 0.8])
def test_force_error_drops_with_the_identified_stiffness(tmp_path, monkeypatch, scale):
    run = simulate(_scenario(tmp_path, scale, curves=2))
    errors = {}
    for name, cfg in (("nominal", IdentificationConfig(use_in_estimator=False)),
                      ("identified", load_identification_config())):
        monkeypatch.setattr(stages, "load_identification_config", lambda cfg=cfg: cfg)
        errors[name] = _curve_body_errors(run, estimate(run), 1200.0, 1480.0)
    fy_nominal, mz_nominal = errors["nominal"]
    fy, mz = errors["identified"]
    # a wrong k_ψ goes straight into M_z (k_ψ ψ*, §7.3 mode (i)), a wrong k_y into F_y
    assert mz_nominal > 0.12 and max(fy_nominal, mz_nominal) > 0.12
    assert fy < 0.05 and mz < 0.05
    assert fy < 0.7 * fy_nominal and mz < 0.3 * mz_nominal


@pytest.mark.slow
def test_message_and_batch_paths_change_the_model_at_the_same_stamp(tmp_path):
    run = simulate(_scenario(tmp_path, 1.2))
    paths = {}
    for batch in (True, False):
        stage_of = {}
        original = stages.EstimatorStage.switch_model

        def switch(self, original=original, stage_of=stage_of):
            stage_of["t"] = self.estimator.t_s
            original(self)

        stages.EstimatorStage.switch_model = switch
        try:
            paths[batch] = (estimate(run, batch=batch), stage_of.get("t"))
        finally:
            stages.EstimatorStage.switch_model = original
    (a, ta), (b, tb) = paths[True], paths[False]
    assert ta is not None and ta == tb
    for name in ("lateral_force_n", "yaw_moment_nm", "state", "force_covariance", "nis"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), name)


def test_a_bad_setting_names_its_key(tmp_path):
    text = (CONFIG / "identification.yaml").read_text().replace("block_s: 0.5", "block_s: -1")
    (tmp_path / "identification.yaml").write_text(text)
    with pytest.raises(ConfigError, match=r"identification\.block_s"):
        load_identification_config(tmp_path / "identification.yaml")
