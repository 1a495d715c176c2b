"""Vehicle and sensor-noise configuration (docs/physics.md §6.3): packaged values, validation."""

import copy
import math
from pathlib import Path

import pytest
import yaml

from rail_adhesion.config import ConfigError, default_config_dir, load_yaml
from rail_adhesion.physics.geometry import ConicalProfile, TabulatedProfile
from rail_adhesion.physics.vehicle import (
    LONGITUDINAL_SENSOR_NAMES,
    SENSOR_NAMES,
    load_sensor_noise,
    load_vehicle,
    vehicle_from_dict,
)

CONFIG = Path(__file__).resolve().parents[1] / "config"


@pytest.fixture(scope="module")
def raw():
    return load_yaml(CONFIG / "vehicle.yaml")


def test_packaged_vehicle_section_6_3_values():
    v = load_vehicle()
    # Hand values: k_ψ = 2·7.25e6·1² ; K_gy = 1.117e5·0.15/0.7465 ; K_gψ = −1.117e5·0.15·0.7465 ;
    # M_s = 1.117e5/9.81 − 1650.
    assert v.yaw_stiffness_nmprad == pytest.approx(1.45e7, rel=1e-12)
    assert v.gravitational_stiffness_npm == pytest.approx(22_445, abs=1)
    assert v.yaw_gravitational_stiffness_nmprad == pytest.approx(-12_508, abs=1)
    assert v.suspended_mass_kg == pytest.approx(9736, abs=1)
    assert v.total_mass_kg * 9.81 == pytest.approx(1.117e5)
    assert v.wheel_load_n == pytest.approx(55_850)
    assert v.yaw_damping_nmsprad == pytest.approx(2.0e4)
    assert (v.wheelset_mass_kg, v.wheelset_yaw_inertia_kgm2) == (1650, 1200)
    assert (v.half_contact_spacing_m, v.rolling_radius_m, v.rail_spacing_m) == (0.7465, 0.4575, 1.5)
    assert (v.flange_clearance_m, v.flange_stiffness_npm) == (0.007, 5e7)
    assert v.preset_family == "paper" and v.spin_method == "linear" and not v.load_transfer
    assert v.source_path == default_config_dir() / "vehicle.yaml"


def test_packaged_vehicle_profile_and_patch():
    v = load_vehicle()
    assert isinstance(v.profile, ConicalProfile)
    assert v.conicity == v.contact_angle_rad == v.profile.contact_angle_rad == 0.15
    p = v.patch
    assert (p.semi_axis_x_m, p.semi_axis_y_m, p.shear_modulus_pa, p.poisson) == (
        0.006, 0.004, 8.0e10, 0.25)


def test_load_transfer_doubles_gravitational_stiffness(raw):
    d = copy.deepcopy(raw)
    d["normal_load"]["load_transfer"] = True
    v = vehicle_from_dict(d)
    assert v.gravitational_stiffness_npm == pytest.approx(2 * 1.117e5 * 0.15 / 0.7465)


def test_explicit_suspended_mass_and_contact_angle(raw):
    d = copy.deepcopy(raw)
    d["suspended_mass"]["mass_kg"] = 5000
    d["profile"]["contact_angle_rad"] = 0.03
    v = vehicle_from_dict(d)
    assert v.suspended_mass_kg == 5000 and v.profile.contact_angle_rad == 0.03
    w = v.with_changes(conicity=0.05)
    assert w.profile.conicity == 0.05 and w.gravitational_stiffness_npm == pytest.approx(
        1.117e5 * 0.05 / 0.7465)


def test_table_profile(raw):
    d = copy.deepcopy(raw)
    d["profile"].update(kind="table", conicity=None, table="profiles/synthetic_cone_arc.csv")
    v = vehicle_from_dict(d)
    assert isinstance(v.profile, TabulatedProfile)
    assert 0.14 < v.conicity < 0.155  # λ_e at 3 mm of the shipped table (README)
    assert v.contact_angle_rad == pytest.approx(math.atan(0.12), rel=1e-6)


def test_scientific_notation_without_dot_or_sign(tmp_path, raw):
    text = (CONFIG / "vehicle.yaml").read_text().replace("7.5e6", "75e5")
    path = tmp_path / "v.yaml"
    path.write_text(text)
    assert load_vehicle(path).lateral_stiffness_npm == 7.5e6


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


BAD = [
    ("unknown_top", _set(["colour"], "red"), "colour"),
    ("unknown_nested", _set(["wheelset", "mass"], 1), "wheelset.mass"),
    ("missing_section", _del(["flange"]), "flange"),
    ("missing_key", _del(["wheelset", "axle_load_n"]), "wheelset.axle_load_n"),
    ("negative_mass", _set(["wheelset", "mass_kg"], -3), "wheelset.mass_kg"),
    ("zero_stiffness", _set(["suspension", "lateral_stiffness_npm"], 0),
     "suspension.lateral_stiffness_npm"),
    ("negative_damping", _set(["suspension", "longitudinal_damping_nspm"], -1.0),
     "suspension.longitudinal_damping_nspm"),
    ("zero_conicity", _set(["profile", "conicity"], 0.0), "profile.conicity"),
    ("big_conicity", _set(["profile", "conicity"], 0.6), "profile.conicity"),
    ("string_number", _set(["wheelset", "yaw_inertia_kgm2"], "1200 kg"),
     "wheelset.yaw_inertia_kgm2"),
    ("bool_number", _set(["wheelset", "rolling_radius_m"], True), "wheelset.rolling_radius_m"),
    ("nan", _set(["contact", "shear_modulus_pa"], float("nan")), "contact.shear_modulus_pa"),
    ("poisson", _set(["contact", "poisson"], 0.7), "contact.poisson"),
    ("spin", _set(["contact", "spin_method"], "quadratic"), "contact.spin_method"),
    ("family", _set(["contact", "preset_family"], "kalker"), "contact.preset_family"),
    ("kind", _set(["profile", "kind"], "s1002"), "profile.kind"),
    ("table_missing", _set(["profile", "kind"], "table"), "profile.table"),
    ("light_axle", _set(["wheelset", "axle_load_n"], 1000.0), "wheelset.axle_load_n"),
    ("semi_axes", _set(["contact", "semi_axis_x_m"], 0.0001), "contact.semi_axis_x_m"),
    ("load_transfer_str", _set(["normal_load", "load_transfer"], "yes"),
     "normal_load.load_transfer"),
    ("section_not_mapping", _set(["suspension"], [1, 2]), "suspension"),
]


@pytest.mark.parametrize("name,mutate,key", BAD, ids=[b[0] for b in BAD])
def test_bad_vehicle_names_the_key(raw, name, mutate, key):
    d = copy.deepcopy(raw)
    mutate(d)
    with pytest.raises(ConfigError) as info:
        vehicle_from_dict(d, source="vehicle.yaml")
    assert info.value.key == key
    msg = str(info.value)
    assert msg.startswith(f"vehicle.yaml: {key}: ") and "\n" not in msg


def test_negative_mass_message():
    d = load_yaml(CONFIG / "vehicle.yaml")
    d["wheelset"]["mass_kg"] = -3
    with pytest.raises(ConfigError, match=r"^vehicle.yaml: wheelset.mass_kg: must be > 0 kg "
                                          r"\(got -3\)$"):
        vehicle_from_dict(d)


@pytest.mark.parametrize("text", ["wheelset: [1, 2\n", "- 1\n- 2\n", ""])
def test_bad_vehicle_file(tmp_path, text):
    path = tmp_path / "broken.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=r"^broken.yaml: "):
        load_vehicle(path)


def test_missing_vehicle_file(tmp_path):
    with pytest.raises(ConfigError, match=r"nothere\.yaml"):
        load_vehicle(tmp_path / "nothere.yaml")


# -- sensors.yaml ----------------------------------------------------------------------------

def test_packaged_sensor_noise():
    noise = load_sensor_noise()
    units = {**SENSOR_NAMES, **LONGITUDINAL_SENSOR_NAMES}
    assert set(noise) == set(units)   # the longitudinal ones are optional, packaged too
    for name, n in noise.items():
        assert n.unit == units[name]
        assert n.white_std > 0 and n.bias_std >= 0
        assert n.reference_rate_hz == 500.0
    gyro = noise["wheelset_gyro"]
    # MEMS-grade: below 0.01 rad/s per sample, bias below the 0.0375 rad/s curving yaw rate.
    assert gyro.white_std < 1e-2 and gyro.bias_std < 1e-3
    assert gyro.white_std_at(125.0) == pytest.approx(gyro.white_std / 2)


@pytest.mark.parametrize("edit,key", [
    (lambda d: d["sensors"].pop("odometry_speed"), "sensors.odometry_speed"),
    (lambda d: d["sensors"]["bogie_gyro"].update(unit="deg/s"), "sensors.bogie_gyro.unit"),
    (lambda d: d["sensors"]["bogie_gyro"].update(white_std=-1.0),
     "sensors.bogie_gyro.white_std"),
    (lambda d: d.update(extra=1), "extra"),
])
def test_bad_sensor_noise(tmp_path, edit, key):
    d = yaml.safe_load((CONFIG / "sensors.yaml").read_text())
    edit(d)
    path = tmp_path / "sensors.yaml"
    path.write_text(yaml.safe_dump(d))
    with pytest.raises(ConfigError) as info:
        load_sensor_noise(path)
    assert info.value.key == key
