"""The bound on telling Dry from Wet in service braking (docs/detection.md §8.6, "Dry vs Wet
under braking: the bound"), scripts/dry_wet_braking_bound.py, against a series expansion of the
Polach law written out here."""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import pytest

from rail_adhesion.physics.contact import PAPER_PRESETS
from rail_adhesion.physics.vehicle import load_vehicle

_SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "dry_wet_braking_bound.py"


@pytest.fixture(scope="module")
def bound():
    spec = importlib.util.spec_from_file_location("dry_wet_braking_bound", _SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclass looks its module up
    spec.loader.exec_module(module)
    return module


def _series_creepage_gap(force_n, q_n, speed_mps, s_lin):
    """With k_A = k_S = 1 the law's bracket is 2ε − 4ε³/3 + 6ε⁵/5 − …; inverted for a held
    force, ε = ε₀ (1 + 2ε₀²/3 + 11ε₀⁴/15), ε₀ = πF/(4Qμ), so s = s_lin (1 + 2ε₀²/3 + 11ε₀⁴/15)
    with s_lin the linear law's creepage (the same for both presets). μ(w) is taken at the
    linear creepage's slip velocity."""
    def stretch(preset):
        mu = preset.mu0 * ((1.0 - preset.a_ratio) * math.exp(-preset.b_spm * speed_mps * s_lin)
                           + preset.a_ratio)
        e0 = math.pi * force_n / (4.0 * q_n * mu)
        return 1.0 + 2.0 * e0 ** 2 / 3.0 + 11.0 * e0 ** 4 / 15.0
    return s_lin * (stretch(PAPER_PRESETS["wet"]) - stretch(PAPER_PRESETS["dry"]))


@pytest.mark.parametrize("decel", [0.9, 1.2])
def test_creepage_gap_follows_the_series(bound, decel):
    vehicle = load_vehicle()
    p = vehicle.patch
    q = 0.5 * vehicle.axle_load_n
    force = bound.braking_force_per_wheel_n(vehicle, decel)
    s_lin = force / (p.shear_modulus_pa * p.semi_axis_x_m * p.semi_axis_y_m * p.c11)
    row = bound.bound_row(decel, 30.0, 20.0, vehicle)
    expected = _series_creepage_gap(force, q, 30.0, s_lin)
    assert row.creepage_wet - row.creepage_dry == pytest.approx(expected, rel=0.05)
    # the linear law's creepage is the small-force limit of both
    assert row.creepage_dry == pytest.approx(s_lin, rel=0.05)


def test_window_std_is_white_noise_over_the_window(bound):
    """σ_s = √(σ_V² + r₀²σ_ω²)/(V√N), N = f L / V, so σ_s ∝ 1/√(L V): 4 × the window or
    4 × the speed, half the std."""
    vehicle = load_vehicle()
    short = bound.window_creepage_std(20.0, 20.0, vehicle)
    assert bound.window_creepage_std(20.0, 80.0, vehicle) == pytest.approx(short / 2.0)
    assert bound.window_creepage_std(80.0, 20.0, vehicle) == pytest.approx(short / 2.0)


def test_service_braking_cannot_reach_the_target_per_window(bound):
    """0.6–1.2 m/s² at 10–45 m/s, 20 m windows: even an ideal detector with every bias and
    the wheel radius known is right on well under 90 % of Dry/Wet windows, and reaching 90 %
    at 1.2 m/s² and 30 m/s would need a window longer than the whole stop (v²/2a = 375 m)."""
    vehicle = load_vehicle()
    for decel in (0.6, 0.9, 1.2):
        for speed in (10.0, 20.0, 30.0, 45.0):
            row = bound.bound_row(decel, speed, 20.0, vehicle)
            assert 0.5 < row.best_right_share < 0.7
    assert bound.bound_row(1.2, 30.0, 20.0, vehicle).window_for_target_m > 30.0 ** 2 / 2.4
