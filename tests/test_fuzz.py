"""Property-based fuzzing (Hypothesis) of the scenario loader, the fault guard and the contact,
track and geometry functions: bad input gives a named error, good input finite output."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rail_adhesion.config import default_config_dir
from rail_adhesion.scenario.loader import ScenarioError, scenario_from_dict

BASE = {"name": "fuzz", "seed": 1, "speed_mps": 20.0,
        "track": {"sections": [{"kind": "straight", "length_m": 50},
                               {"kind": "transition", "length_m": 20},
                               {"kind": "curve", "length_m": 60, "radius_m": 600, "cant_mm": 80,
                                "direction": "left"}],
                  "irregularity": {"kind": "none"}},
        "adhesion": {"default": "dry", "patches": [{"start_m": 10, "end_m": 30,
                                                    "condition": "low"}]},
        "sensors": {"rate_hz": 100, "noise_scale": 1.0}}
PATHS = [("name",), ("seed",), ("speed_mps",), ("track",), ("track", "sections"),
         ("track", "irregularity"), ("adhesion",), ("adhesion", "default"),
         ("adhesion", "patches"), ("sensors",), ("sensors", "rate_hz"),
         ("sensors", "noise_scale"), ("extra_key",)]
VALUES = st.one_of(
    st.none(), st.booleans(), st.integers(-10**6, 10**6),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=8),
    st.lists(st.integers(-5, 5), max_size=3),
    st.dictionaries(st.text(max_size=5), st.integers(), max_size=2),
    st.just([{"kind": "curve", "length_m": 10, "radius_m": 50}]),
    st.just([{"start_m": 40, "end_m": 20, "condition": "wet"}]),
)
SLOW = settings(max_examples=150, suppress_health_check=[HealthCheck.too_slow], deadline=None)


@SLOW
@given(st.lists(st.tuples(st.sampled_from(PATHS), VALUES, st.booleans()), min_size=1,
                max_size=4))
def test_scenario_from_dict_never_raises_anything_else(edits):
    d = copy.deepcopy(BASE)
    for path, value, delete in edits:
        node = d
        for k in path[:-1]:
            if not isinstance(node, dict) or not isinstance(node.get(k), dict):
                break
            node = node[k]
        else:
            if isinstance(node, dict):
                if delete:
                    node.pop(path[-1], None)
                else:
                    node[path[-1]] = value
    try:
        sc = scenario_from_dict(d, base_dir=default_config_dir())
    except ScenarioError as exc:
        from rail_adhesion.cli.common import one_line

        assert "\n" not in one_line(exc) and exc.key is not None
        return
    assert sc.track.length_m > 0 and math.isfinite(sc.speed_mps) and sc.speed_mps > 0


@SLOW
@given(st.recursive(st.one_of(st.none(), st.integers(), st.floats(), st.text(max_size=4)),
                    lambda inner: st.one_of(st.lists(inner, max_size=3),
                                            st.dictionaries(st.text(max_size=6), inner,
                                                            max_size=4)),
                    max_leaves=12))
def test_scenario_from_random_documents(doc):
    """Any document: a Scenario or a ScenarioError, which the CLI prints as one line (a key
    read from the file may itself hold a line break)."""
    from rail_adhesion.cli.common import one_line

    try:
        scenario_from_dict(doc, base_dir=default_config_dir())
    except ScenarioError as exc:
        assert "\n" not in one_line(exc) and exc.key is not None


@SLOW
@given(st.lists(st.tuples(st.integers(0, 3), st.integers(-10**10, 10**10),
                          st.floats(allow_nan=True), st.floats(allow_nan=True)), max_size=60))
def test_guard_verdicts_are_consistent(messages):
    """Whatever arrives, an accepted reading is finite and in range."""
    from rail_adhesion.estimation.faults import FIELD_NAMES, SensorGuard, load_fault_config

    cfg = load_fault_config()
    g = SensorGuard(cfg)
    for kind, t_ns, a, b in messages:
        v = g.check(kind, t_ns, a, b)
        for ok, value, name in zip(v.valid, (a, b), FIELD_NAMES[kind], strict=True):
            if v.accept and ok:
                lo, hi = cfg.ranges.get(name, (-math.inf, math.inf))
                assert math.isfinite(value) and lo <= value <= hi
    assert sum(g.counts.values()) >= 0


FINITE = st.floats(-1e3, 1e3, allow_nan=False)


@SLOW
@given(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), st.floats(-5.0, 5.0),
       st.floats(1e3, 2e5), st.floats(0.1, 120.0),
       st.sampled_from(["dry", "wet", "low", "very_low"]))
def test_wheel_creep_forces_are_finite(sx, sy, spin, load_n, speed, condition):
    from rail_adhesion.physics.contact import ContactPatch, preset_family, wheel_creep_forces
    from rail_adhesion.physics.vehicle import load_vehicle

    vehicle = load_vehicle()
    preset = preset_family(vehicle.preset_family)[condition]
    patch: ContactPatch = vehicle.patch
    out = wheel_creep_forces(sx, sy, spin, load_n, speed, preset, patch)
    values = np.concatenate([np.ravel(np.asarray(v, dtype=float)) for v in out])
    assert np.isfinite(values).all()


@SLOW
@given(st.floats(-1e4, 1e4))
def test_track_functions_are_finite(x):
    from rail_adhesion.scenario.loader import scenario_from_dict

    track = _track()
    for f in (track.curvature, track.curvature_gradient, track.cant_rad, track.cant_gradient):
        assert math.isfinite(float(f(x)))
    assert all(math.isfinite(float(v)) for v in track.irregularity(x))
    del scenario_from_dict


@SLOW
@given(st.floats(-0.02, 0.02))
def test_geometry_is_finite(y):
    from rail_adhesion.physics.vehicle import load_vehicle

    profile = load_vehicle().profile
    geo = profile.evaluate(y)
    for name in geo.__dataclass_fields__:
        value = getattr(geo, name)
        assert np.isfinite(np.asarray(value, dtype=float)).all(), name


_TRACK = {}


def _track():
    if "t" not in _TRACK:
        d = copy.deepcopy(BASE)
        d["track"]["irregularity"] = {"kind": "psd", "level": "high"}
        _TRACK["t"] = scenario_from_dict(d, base_dir=default_config_dir()).track
    return _TRACK["t"]


def test_base_scenario_is_valid():
    assert scenario_from_dict(BASE, base_dir=default_config_dir()).track.length_m == 130.0


pytestmark = pytest.mark.filterwarnings("ignore::RuntimeWarning")
