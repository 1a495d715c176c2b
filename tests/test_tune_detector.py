"""The oracle of scripts/tune_detector.py (``cache --known``): the model handed the truth's
fields, read here from the scenario's own truth vehicle file, nothing else changed."""

from __future__ import annotations

import argparse
import importlib.util
import sys
from pathlib import Path

import pytest

from rail_adhesion.evaluation.batch import scenario_with_seed

_ROOT = Path(__file__).resolve().parents[1]
_SCENARIO = _ROOT / "config" / "scenarios" / "tuning_mismatch_b" / "g4242_039.yaml"


@pytest.fixture(scope="module")
def tune():
    spec = importlib.util.spec_from_file_location("tune_detector",
                                                  _ROOT / "scripts" / "tune_detector.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def test_known_conicity_is_the_truth_vehicles_and_nothing_else(tune):
    scenario = scenario_with_seed(_SCENARIO, 0)
    nominal, truth = scenario.vehicle, scenario.truth_vehicle
    assert truth.conicity != pytest.approx(nominal.conicity)  # the draw (index.csv: 0.101)
    known = tune.with_known(scenario, ("conicity",))
    assert known.vehicle.conicity == truth.conicity == pytest.approx(0.101)
    assert known.vehicle.lateral_stiffness_npm == nominal.lateral_stiffness_npm
    assert known.database_track is scenario.database_track
    assert known.track is scenario.track and known.truth_vehicle is truth


def test_known_vehicle_and_track(tune):
    scenario = scenario_with_seed(_SCENARIO, 0)
    known = tune.with_known(scenario, ("vehicle", "track"))
    truth = scenario.truth_vehicle
    for field in ("lateral_stiffness_npm", "lateral_damping_nspm", "axle_load_n",
                  "suspended_mass_kg", "conicity", "patch"):
        assert getattr(known.vehicle, field) == getattr(truth, field)
    assert known.database_track is scenario.track
    assert scenario.database_track is not scenario.track  # the database has its errors
    assert tune.with_known(scenario, ()) is scenario


def test_unknown_group_is_refused(tune):
    with pytest.raises(argparse.ArgumentTypeError, match="unknown group 'wheel'"):
        tune._known_groups("conicity,wheel")
    assert tune._known_groups("vehicle,track") == ("vehicle", "track")


def test_known_chainage_keeps_the_databases_radius_and_cant_errors(tune):
    scenario = scenario_with_seed(_SCENARIO, 0)  # radius × 0.984, cant +1.8 mm, −3.8 m
    true, stored = scenario.track.sections, scenario.database_track.sections
    known = tune.with_known(scenario, ("chainage",)).database_track.sections
    assert stored[0].length_m == pytest.approx(true[0].length_m - 3.8)
    assert known[0].length_m == true[0].length_m
    curves = [k for k, s in enumerate(true) if s.kind == "curve"]
    assert curves
    for k in curves:
        assert known[k].radius_m == stored[k].radius_m == pytest.approx(0.984 * true[k].radius_m)
        assert known[k].cant_mm == stored[k].cant_mm == pytest.approx(true[k].cant_mm + 1.8)
    radius = tune.with_known(scenario, ("radius",)).database_track.sections
    assert all(radius[k].radius_m == true[k].radius_m for k in curves)
    assert radius[0].length_m == stored[0].length_m
