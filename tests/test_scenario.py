"""Scenario files (docs/interface.md "Scenario file"): loading, defaults, validation messages."""

import copy
import math
import pickle
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from rail_adhesion.config import ConfigError, load_yaml
from rail_adhesion.scenario.loader import (
    Scenario,
    ScenarioError,
    load_scenario,
    scenario_from_dict,
)

CONFIG = Path(__file__).resolve().parents[1] / "config"
SCENARIOS = sorted((CONFIG / "scenarios").glob("*.yaml"))

BASE = {
    "name": "curve_leaf_patch",
    "seed": 7,
    "speed_mps": 30.0,
    "track": {
        "geo_origin": {"lat_deg": 52.765, "lon_deg": -1.23, "heading_deg": 90.0},
        "sections": [
            {"kind": "straight", "length_m": 300},
            {"kind": "transition", "length_m": 80},
            {"kind": "curve", "length_m": 400, "radius_m": 600, "cant_mm": 100,
             "direction": "right"},
            {"kind": "transition", "length_m": 80},
            {"kind": "straight", "length_m": 300},
        ],
        "irregularity": {"kind": "psd", "level": "low"},
    },
    "adhesion": {"default": "dry", "patches": [{"start_m": 520, "end_m": 600,
                                                 "condition": "low"}]},
    "sensors": {"rate_hz": 500, "noise_scale": 1.0},
}


def build(d, tmp_path=None):
    return scenario_from_dict(d, base_dir=tmp_path or CONFIG / "scenarios", source="s.yaml")


def test_default_scenario():
    s = load_scenario()
    assert isinstance(s, Scenario)
    assert s.name == "default_curve" and s.seed == 7 and s.speed_mps == 30.0
    assert s.track.length_m == 1160 and s.duration_s == pytest.approx(1160 / 30)
    assert s.track.curvature(580.0) == pytest.approx(1 / 800)
    assert s.track.cant_rad(580.0) == pytest.approx(math.asin(0.12 / 1.5))
    assert s.adhesion.condition(550.0) == "low" and s.adhesion.condition(100.0) == "dry"
    assert s.sensors.rate_hz == 500 and s.sensors.noise_scale == 1.0
    assert "wheelset_gyro" in s.sensors.noise
    assert s.track.latlon(0.0) == pytest.approx((52.765, -1.23))
    assert s.track.irregularity_model is not None and s.track.irregularity_model.level == "low"
    assert s.source_path == CONFIG / "scenarios" / "default.yaml"
    assert s.vehicle.yaw_stiffness_nmprad == pytest.approx(1.45e7)


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_shipped_scenarios_load(path):
    s = load_scenario(path)
    assert s.track.length_m > 0
    assert np.all(np.abs(s.track.curvature(np.linspace(0, s.track.length_m, 500))) <= 1e-2)
    assert len(SCENARIOS) >= 4


def test_left_curve_example_is_left():
    s = load_scenario(CONFIG / "scenarios" / "left_curve_wet.yaml")
    x = 600.0
    assert s.track.curvature(x) == pytest.approx(-1 / 1200)
    assert s.track.cant_rad(x) < 0 and s.adhesion.default == "wet"
    assert s.track.cant_deficiency_mps2(x, s.speed_mps) == pytest.approx(-0.096, abs=1e-3)


def test_defaults_for_optional_keys():
    d = {"name": "x", "speed_mps": 10, "track": {"sections": [{"kind": "straight",
                                                              "length_m": 50}]}}
    s = build(d)
    assert s.seed == 0 and s.adhesion.default == "dry" and s.adhesion.patches == ()
    assert s.sensors.rate_hz == 500 and s.sensors.noise_scale == 1.0
    assert s.track.irregularity_model is None and math.isnan(s.track.latlon(10.0)[0])
    assert s.track.irregularity(5.0) == (0.0, 0.0)


def test_vehicle_path_relative_to_scenario_then_package(tmp_path):
    text = (CONFIG / "vehicle.yaml").read_text().replace("conicity: 0.15", "conicity: 0.05")
    (tmp_path / "mine.yaml").write_text(text)
    d = copy.deepcopy(BASE)
    d["vehicle"] = "mine.yaml"
    assert build(d, tmp_path).vehicle.conicity == 0.05
    d["vehicle"] = "config/vehicle.yaml"  # as in docs/interface.md: relative to the package share
    assert build(d, tmp_path).vehicle.conicity == 0.15


def test_same_seed_same_track():
    a, b = build(copy.deepcopy(BASE)), build(copy.deepcopy(BASE))
    x = np.linspace(0, 1000, 50)
    np.testing.assert_array_equal(a.track.irregularity(x)[0], b.track.irregularity(x)[0])
    d = copy.deepcopy(BASE)
    d["seed"] = 8
    assert not np.allclose(build(d).track.irregularity(x)[0], a.track.irregularity(x)[0])


def _set(path, value):
    def f(d):
        node = d
        for k in path[:-1]:
            node = node[k]
        node[path[-1]] = value
    return f


def _del(path):
    def f(d):
        node = d
        for k in path[:-1]:
            node = node[k]
        del node[path[-1]]
    return f


def _chain(*fs):
    def f(d):
        for g in fs:
            g(d)
    return f


S = ["track", "sections"]
P = ["adhesion", "patches"]
BAD = [
    ("unknown_top", _set(["colour"], 1), "colour", "unknown key"),
    ("missing_name", _del(["name"]), "name", "missing required key"),
    ("missing_speed", _del(["speed_mps"]), "speed_mps", "missing"),
    ("missing_sections", _del(S), "track.sections", "missing"),
    ("bad_name", _set(["name"], "Curve-1"), "name", "[a-z0-9_]+"),
    ("name_not_str", _set(["name"], 12), "name", "string"),
    ("zero_speed", _set(["speed_mps"], 0), "speed_mps", "> 0"),
    ("speed_str", _set(["speed_mps"], "fast"), "speed_mps", "number"),
    ("seed_float", _set(["seed"], 1.5), "seed", "integer"),
    ("seed_negative", _set(["seed"], -1), "seed", ">= 0"),
    ("negative_length", _set([*S, 0, "length_m"], -300), "track.sections[0].length_m", "> 0"),
    ("zero_length", _set([*S, 1, "length_m"], 0), "track.sections[1].length_m", "> 0"),
    ("small_radius", _set([*S, 2, "radius_m"], 50), "track.sections[2].radius_m",
     "must be >= 100 m (got 50)"),
    ("curve_without_radius", _del([*S, 2, "radius_m"]), "track.sections[2].radius_m", "missing"),
    ("curve_without_direction", _del([*S, 2, "direction"]), "track.sections[2].direction",
     "missing"),
    ("bad_direction", _set([*S, 2, "direction"], "up"), "track.sections[2].direction",
     "right, left"),
    ("negative_cant", _set([*S, 2, "cant_mm"], -10), "track.sections[2].cant_mm", ">= 0"),
    ("huge_cant", _set([*S, 2, "cant_mm"], 900), "track.sections[2].cant_mm", "<= 200"),
    ("radius_on_straight", _set([*S, 0, "radius_m"], 500), "track.sections[0].radius_m",
     "unknown key"),
    ("unknown_kind", _set([*S, 0, "kind"], "spiral"), "track.sections[0].kind", "one of"),
    ("section_no_kind", _del([*S, 0, "kind"]), "track.sections[0].kind", "missing"),
    ("section_not_mapping", _set([*S, 0], "straight"), "track.sections[0]", "mapping"),
    ("empty_sections", _set(S, []), "track.sections", "non-empty"),
    ("transition_of_nothing", _set(S, [{"kind": "straight", "length_m": 10},
                                       {"kind": "transition", "length_m": 10},
                                       {"kind": "straight", "length_m": 10}]),
     "track.sections[1]", "needs a curve"),
    ("double_transition", lambda d: d["track"]["sections"].insert(
        1, {"kind": "transition", "length_m": 10}), "track.sections[1]", "adjoin"),
    ("unknown_track_key", _set(["track", "gauge_mm"], 1435), "track.gauge_mm", "unknown"),
    ("irregularity_level", _set(["track", "irregularity", "level"], "medium"),
     "track.irregularity.level", "low, high"),
    ("irregularity_kind", _set(["track", "irregularity"], {"kind": "measured"}),
     "track.irregularity.kind", "one of"),
    ("none_with_level", _set(["track", "irregularity"], {"kind": "none", "level": "low"}),
     "track.irregularity.level", "unknown key"),
    ("psd_without_level", _set(["track", "irregularity"], {"kind": "psd"}),
     "track.irregularity.level", "missing"),
    ("band_inverted", _set(["track", "irregularity"], {"kind": "psd", "level": "low",
                                                       "wavelength_min_m": 50,
                                                       "wavelength_max_m": 20}),
     "track.irregularity.wavelength_max_m", "> 50"),
    ("geo_lat", _set(["track", "geo_origin", "lat_deg"], 95), "track.geo_origin.lat_deg",
     "<= 90"),
    ("geo_heading", _set(["track", "geo_origin", "heading_deg"], 360),
     "track.geo_origin.heading_deg", "< 360"),
    ("geo_missing_lon", _del(["track", "geo_origin", "lon_deg"]), "track.geo_origin.lon_deg",
     "missing"),
    ("unknown_condition", _set([*P, 0, "condition"], "leaves"), "adhesion.patches[0].condition",
     "one of"),
    ("unknown_default", _set(["adhesion", "default"], "icy"), "adhesion.default", "one of"),
    ("overlap", lambda d: d["adhesion"]["patches"].append(
        {"start_m": 590, "end_m": 700, "condition": "wet"}), "adhesion.patches[1]", "overlaps"),
    ("patch_outside", _set([*P, 0, "end_m"], 1200), "adhesion.patches[0].end_m",
     "track length 1160"),
    ("patch_negative", _set([*P, 0, "start_m"], -5), "adhesion.patches[0].start_m", ">= 0"),
    ("patch_reversed", _set([*P, 0, "end_m"], 500), "adhesion.patches[0].end_m", "> 520"),
    ("patch_unknown_key", _set([*P, 0, "mu"], 0.1), "adhesion.patches[0].mu", "unknown"),
    ("patches_not_list", _set(P, {"start_m": 1}), "adhesion.patches", "list"),
    ("rate_zero", _set(["sensors", "rate_hz"], 0), "sensors.rate_hz", "> 0"),
    ("noise_negative", _set(["sensors", "noise_scale"], -0.1), "sensors.noise_scale", ">= 0"),
    ("sensor_unknown", _set(["sensors", "topic"], "/imu"), "sensors.topic", "unknown"),
    ("rate_bool", _set(["sensors", "rate_hz"], True), "sensors.rate_hz", "number"),
    ("vehicle_missing", _set(["vehicle"], "nope/vehicle.yaml"), "vehicle", "not found"),
    ("nan_speed", _set(["speed_mps"], float("nan")), "speed_mps", "finite"),
    ("track_not_mapping", _set(["track"], [1, 2]), "track", "mapping"),
    ("both_bad_first_reported", _chain(_set(["speed_mps"], -1), _set(["seed"], -1)), "seed",
     ">= 0"),
]


@pytest.mark.parametrize("name,mutate,key,fragment", BAD, ids=[b[0] for b in BAD])
def test_bad_scenario_names_the_key(name, mutate, key, fragment):
    d = copy.deepcopy(BASE)
    mutate(d)
    with pytest.raises(ScenarioError) as info:
        build(d)
    msg = str(info.value)
    assert info.value.key == key
    assert msg.startswith(f"s.yaml: {key}: ") and "\n" not in msg
    assert fragment in msg


def test_message_example_from_the_spec():
    d = copy.deepcopy(BASE)
    d["track"]["sections"][2]["radius_m"] = 50
    with pytest.raises(ScenarioError) as info:
        build(d)
    assert str(info.value) == "s.yaml: track.sections[2].radius_m: must be >= 100 m (got 50)"
    assert isinstance(info.value, ConfigError) and isinstance(info.value, ValueError)


@pytest.mark.parametrize("text,fragment", [
    ("name: a\nspeed_mps: [1,\n", "invalid YAML at line"),
    ("- name: a\n", "<top level>: must be a mapping (got list)"),
    ("", "<top level>: must be a mapping (got null)"),
    ("name: a\n\tspeed_mps: 1\n", "invalid YAML"),
    ("name: a\nspeed_mps: 1\nspeed_mps: 2\n", "invalid YAML at line 3, column 1: duplicate key"),
])
def test_bad_scenario_files(tmp_path, text, fragment):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    msg = str(info.value)
    assert msg.startswith("bad.yaml: ") and fragment in msg and "\n" not in msg


def test_errors_pickle():
    err = ScenarioError("s.yaml", "speed_mps", "must be > 0 m/s (got 0)")
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is ScenarioError and str(back) == str(err) and back.key == "speed_mps"


def test_missing_scenario_file(tmp_path):
    with pytest.raises(ScenarioError, match=r"gone\.yaml"):
        load_scenario(tmp_path / "gone.yaml")


def test_bad_vehicle_reported_with_vehicle_file(tmp_path):
    d = load_yaml(CONFIG / "vehicle.yaml")
    d["wheelset"]["mass_kg"] = -3
    (tmp_path / "veh.yaml").write_text(yaml.safe_dump(d))
    s = copy.deepcopy(BASE)
    s["vehicle"] = "veh.yaml"
    with pytest.raises(ConfigError, match=r"^veh.yaml: wheelset.mass_kg: must be > 0"):
        build(s, tmp_path)


@settings(deadline=None)
@given(lengths=st.lists(st.floats(1.0, 500.0), min_size=1, max_size=6),
       radius=st.floats(100.0, 5000.0))
def test_random_valid_tracks_load(lengths, radius):
    sections = [{"kind": "straight", "length_m": lengths[0]}]
    for i, length in enumerate(lengths[1:]):
        sections.append({"kind": "curve", "length_m": length, "radius_m": radius,
                         "direction": "right" if i % 2 else "left"})
    d = {"name": "h", "speed_mps": 20.0, "track": {"sections": sections}}
    s = build(d)
    assert s.track.length_m == pytest.approx(sum(lengths))
