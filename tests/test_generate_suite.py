"""``rail-adhesion generate-suite``: seeded, reproducible, every file valid and within the
published ranges (docs/detection.md "Generated suites"), and it runs offline."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

from rail_adhesion.cli.main import main
from rail_adhesion.config import load_yaml
from rail_adhesion.pipeline.engine import run_offline
from rail_adhesion.scenario.generate import generate_suite
from rail_adhesion.scenario.loader import load_scenario


def _files(d):
    return {p.relative_to(d).as_posix(): p.read_bytes() for p in sorted(d.rglob("*"))
            if p.is_file()}


def test_same_seed_same_files_and_prefix_independent_of_count(tmp_path):
    a, b, c = tmp_path / "a", tmp_path / "b", tmp_path / "c"
    generate_suite(a, 4, seed=11, mismatch="realistic")
    generate_suite(b, 4, seed=11, mismatch="realistic")
    generate_suite(c, 2, seed=11, mismatch="realistic")
    fa, fb, fc = _files(a), _files(b), _files(c)
    assert fa == fb
    assert all(fa[k] == v for k, v in fc.items() if k != "index.csv")
    d = tmp_path / "d"
    generate_suite(d, 4, seed=12, mismatch="realistic")
    assert _files(d)["g12_000.yaml"] != fa["g11_000.yaml"]


def test_every_file_valid_and_within_the_ranges(tmp_path):
    paths = generate_suite(tmp_path, 12, seed=5, mismatch="realistic")
    with open(tmp_path / "index.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["name"] for r in rows] == [p.stem for p in paths]
    for p in paths:
        s = load_scenario(p)   # every check of the loader passes
        assert 15.0 <= s.speed_mps <= 55.0
        curves = [(i, c) for i, c in enumerate(s.track.sections) if c.kind == "curve"]
        assert 1 <= len(curves) <= 3
        for i, c in curves:
            assert 300.0 <= c.radius_m <= 5000.0 and 0.0 <= c.cant_mm <= 150.0
            mid = s.track.breakpoints_m[i] + 0.5 * c.length_m
            # a_nc = V²/R − g θ, θ = asin(h / 2b_r)
            a_nc = s.speed_mps**2 / c.radius_m - 9.81 * math.asin(c.cant_mm / 1500.0)
            assert abs(a_nc) <= 1.0 + 1e-9
            assert float(s.track.cant_deficiency_mps2(mid, s.speed_mps)) == pytest.approx(
                math.copysign(1, c.sign) * a_nc, abs=1e-9)
        assert s.adhesion.default in ("dry", "wet")
        for start, end, cond in s.adhesion.patches:
            assert 20.0 <= end - start <= 200.0 + 0.1 and start >= 600.0
            assert cond in ("low", "very_low")
        assert 0.5 <= s.sensors.noise_scale <= 2.0
        # the truth differs from the nominal within the ranges
        nominal, truth = s.vehicle, s.truth_vehicle
        assert 0.9 <= truth.axle_load_n / nominal.axle_load_n <= 1.25
        assert 0.85 <= truth.lateral_stiffness_npm / nominal.lateral_stiffness_npm <= 1.30
        assert 0.08 <= truth.conicity <= 0.30
        raw = load_yaml(p)
        assert 0.8 <= raw["truth"]["creep_coefficient_scale"] <= 1.2
        assert 0.92 <= raw["track_database"]["radius_scale"] <= 1.08
        assert abs(raw["track_database"]["cant_offset_mm"]) <= 12.0
        assert abs(raw["track_database"]["chainage_offset_m"]) <= 25.0
        assert 0.005 <= abs(raw["positioning"]["odometry_scale_error"]) <= 0.015
        assert 2.0 <= raw["positioning"]["gnss_noise_m"] <= 5.0
        assert s.database_track is not s.track


def test_no_mismatch_means_the_model_is_the_truth(tmp_path):
    for p in generate_suite(tmp_path, 3, seed=1, mismatch="none"):
        s = load_scenario(p)
        assert s.truth_vehicle is s.vehicle and s.database_track is s.track
        assert not s.positioning.gnss


def test_a_generated_scenario_runs_offline(tmp_path):
    paths = generate_suite(tmp_path, 6, seed=21, mismatch="realistic")
    shortest = min((load_scenario(p) for p in paths), key=lambda s: s.duration_s)
    result = run_offline(shortest)
    n = len(result.simulation.truth)
    assert n == len(result.estimates) > 0
    assert np.all(np.isfinite(result.estimates.lateral_force_n))
    # the positioning errors reached the odometry: chainage × (1 + e), up to its noise
    e = shortest.positioning.odometry_scale_error
    x = result.simulation.truth.chainage_m
    odo = result.simulation.readings["odometry_chainage"]
    assert np.median((odo[-100:] - x[-100:]) / x[-100:]) == pytest.approx(e, abs=2e-3)


@pytest.mark.parametrize("args, needle", [
    (["--count", "0"], "--count 0"),
    (["--count", "3", "--seed", "-1"], "--seed -1"),
])
def test_bad_options_exit_2_with_one_line(tmp_path, capsys, args, needle):
    assert main(["generate-suite", "--out", str(tmp_path / "o"), *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0]


def test_unknown_mismatch_mode_is_refused(tmp_path):
    with pytest.raises(SystemExit) as exc:
        main(["generate-suite", "--out", str(tmp_path), "--count", "1", "--mismatch", "wild"])
    assert exc.value.code == 2
