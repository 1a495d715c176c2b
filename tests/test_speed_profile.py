"""The speed profile against closed forms of constant acceleration (docs/physics.md §5.4)."""

import math

import pytest

from rail_adhesion.config import ConfigError
from rail_adhesion.physics.speed_profile import SpeedProfile

POINTS = [{"chainage_m": 0, "speed_mps": 12}, {"chainage_m": 500, "speed_mps": 35},
          {"chainage_m": 1500, "speed_mps": 35},
          {"chainage_m": 1900, "speed_mps": 0, "dwell_s": 30},
          {"chainage_m": 2400, "speed_mps": 20}]


@pytest.fixture
def profile():
    return SpeedProfile.read(POINTS, "test.yaml")


def test_brake_to_a_stop_is_the_contract_example(profile):
    # 35 m/s at 1500 m to a stop at 1900 m: a = -35²/(2·400) = -1.53125 m/s²
    assert profile.acceleration_at(1700.0) == pytest.approx(-1.53125, rel=1e-12)
    # v² linear: halfway in chainage, v² is half of 35²
    assert profile.speed_at(1700.0) == pytest.approx(35.0 / math.sqrt(2.0), rel=1e-12)
    assert profile.speed_at(1900.0) == 0.0


def test_speeds_at_the_points_and_beyond(profile):
    for p in POINTS:
        assert profile.speed_at(p["chainage_m"]) == pytest.approx(p["speed_mps"], abs=1e-12)
    assert profile.speed_at(10_000.0) == 20.0
    assert profile.acceleration_at(10_000.0) == 0.0
    assert profile.acceleration_at(1000.0) == 0.0  # cruising


def test_times_follow_constant_acceleration(profile):
    t_accel = (35.0 - 12.0) / ((35.0**2 - 12.0**2) / 1000.0)  # Δv / a
    t_cruise = 1000.0 / 35.0
    t_brake = 35.0 / 1.53125
    assert profile.time_at(500.0) == pytest.approx(t_accel, rel=1e-12)
    assert profile.time_at(1900.0) == pytest.approx(t_accel + t_cruise + t_brake, rel=1e-12)
    # after the stop: the dwell, then a departure at a = 20²/1000 from rest, t = sqrt(2 d / a)
    a_dep = 20.0**2 / 1000.0
    t_dep = math.sqrt(2 * 100.0 / a_dep)
    assert profile.time_at(2000.0) == pytest.approx(
        t_accel + t_cruise + t_brake + 30.0 + t_dep, rel=1e-12)


def test_a_stop_at_the_end_makes_a_finite_run():
    p = SpeedProfile.read([{"chainage_m": 0, "speed_mps": 30},
                           {"chainage_m": 450, "speed_mps": 0}], "x")
    assert p.duration_s(450.0) == pytest.approx(2 * 450.0 / 30.0)
    assert p.duration_s(600.0) == math.inf  # stops short of the route's end for good
    assert p.stop_at(449.0, tolerance_m=2.0).chainage_m == 450.0


def test_a_constant_speed_is_one_point():
    p = SpeedProfile.constant(25.0)
    assert p.is_constant and p.speed_at(123.0) == 25.0 and p.acceleration_at(5.0) == 0.0
    assert p.time_at(1000.0) == pytest.approx(40.0)


@pytest.mark.parametrize("points, key", [
    ([], "speed_profile"),
    ("fast", "speed_profile"),
    ([{"chainage_m": 10, "speed_mps": 5}], "speed_profile[0].chainage_m"),
    ([{"chainage_m": 0, "speed_mps": 5}, {"chainage_m": 0, "speed_mps": 6}],
     "speed_profile[1].chainage_m"),
    ([{"chainage_m": 0, "speed_mps": 0}, {"chainage_m": 50, "speed_mps": 0}],
     "speed_profile[1].speed_mps"),
    ([{"chainage_m": 0, "speed_mps": -1}], "speed_profile[0].speed_mps"),
    ([{"chainage_m": 0, "speed_mps": float("nan")}], "speed_profile[0].speed_mps"),
    ([{"chainage_m": 0, "speed_mps": 5, "dwell_s": -2}], "speed_profile[0].dwell_s"),
    ([{"chainage_m": 0, "speed_mps": 5, "speed": 3}], "speed_profile[0]"),
    ([{"chainage_m": 0, "speed_mps": 0}], "speed_profile[0].speed_mps"),
])
def test_bad_profiles_name_the_key(points, key):
    with pytest.raises(ConfigError) as err:
        SpeedProfile.read(points, "s.yaml")
    assert err.value.key.startswith(key)
    assert "\n" not in str(err.value)
