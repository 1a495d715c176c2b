"""Detection that survives a vehicle apart from the model (issue item "detection that survives
mismatch", docs/detection.md "Detection under mismatch"): Dry and Wet runs of the tuning suite
whose simulated vehicle is stiffer or softer, more heavily loaded, or whose contact has smaller
creep coefficients than the nominal model of the estimator and detector must not be called Low.

The expected value is the scenario's own truth (no patch: the true condition is Dry or Wet
everywhere), not an output of the code: no Low or Very Low event, and at least 98 % of the
windows (the §9.2 normal-running target) not called Low or Very Low."""

from __future__ import annotations

import copy

import pytest
import yaml

from rail_adhesion.config import default_config_dir, load_yaml
from rail_adhesion.evaluation.detection import score_run
from rail_adhesion.pipeline.engine import run_offline
from rail_adhesion.scenario.loader import scenario_from_dict

SUITE = default_config_dir() / "scenarios" / "suite"
#: the tuning suite's patch-free curves: Dry R = 800 m at 30 m/s, Wet R = 600 m at 22 m/s
ROUTES = ("s03_right_r800_v30_dry_clean", "s04_left_r600_v22_wet_clean")

#: the ends of the generated suites' realistic ranges (docs/detection.md "Generated suites"):
#: primary stiffness × 0.85–1.30, axle load × 0.90–1.25, Kalker coefficients × 0.8–1.2
STIFFER_WET = pytest.mark.xfail(
    strict=True, reason="with the primary stiffness 30 % above the model 4 of the 159 scored "
    "Wet windows are Low or Very Low (target <= 2 %): 600-680 m on the straight before the "
    "first curve, where the stiffness is not identified yet (docs/estimator.md §7.12), and "
    "780-805 m in the entry transition, all decided by the response bank's likelihood (no "
    "slope ratio in those windows); the cant-deficiency error state (docs/estimator.md §7.2) "
    "does not change them. The Dry R 800 m case passes since the identification "
    "(docs/detection.md 'Detection under mismatch')")
VARIANTS = ("stiffer", "softer", "heavier", "creep_coefficients")
CASES = [pytest.param(route, variant, marks=STIFFER_WET)
         if (route, variant) == (ROUTES[1], "stiffer") else (route, variant)
         for route in ROUTES for variant in VARIANTS]


def _truth(variant: str, tmp_path) -> dict:
    """The scenario's ``truth`` key for ``variant`` (a truth vehicle file in ``tmp_path``)."""
    if variant == "creep_coefficients":
        return {"creep_coefficient_scale": 0.8}
    vehicle = copy.deepcopy(load_yaml(default_config_dir() / "vehicle.yaml"))
    if variant == "heavier":
        vehicle["wheelset"]["axle_load_n"] = float(vehicle["wheelset"]["axle_load_n"]) * 1.25
    else:
        scale = 1.3 if variant == "stiffer" else 0.85
        for key in ("lateral_stiffness_npm", "longitudinal_stiffness_npm"):
            vehicle["suspension"][key] = float(vehicle["suspension"][key]) * scale
    path = tmp_path / f"truth_{variant}.yaml"
    path.write_text(yaml.safe_dump(vehicle))
    return {"vehicle": str(path)}


@pytest.mark.parametrize(("route", "variant"), CASES)
def test_dry_and_wet_with_vehicle_apart_from_model_not_called_low(route, variant, tmp_path):
    data = copy.deepcopy(load_yaml(SUITE / f"{route}.yaml"))
    data["truth"] = _truth(variant, tmp_path)
    scenario = scenario_from_dict(data, base_dir=SUITE)
    assert scenario.truth_vehicle != scenario.vehicle or variant == "creep_coefficients"
    scores = score_run(run_offline(scenario, track_source="database"))
    background = 0 if scores["background"] == "dry" else 1
    assert not scores["patches"]
    assert scores["events"] == []
    row = scores["window_confusion"][background]
    assert sum(row) > 100
    assert (row[2] + row[3]) / sum(row) <= 0.02
