"""`rail-adhesion run --engine offline`: a scenario becomes a bag that independent readers open."""

from __future__ import annotations

import subprocess
import textwrap

import numpy as np
import pytest
from conftest import INSTALL_LIB

pytestmark = pytest.mark.ros

SHORT = textwrap.dedent("""\
    name: short_curve
    seed: 3
    speed_mps: 25.0
    track:
      geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
      sections:
        - {kind: straight, length_m: 20}
        - {kind: transition, length_m: 20}
        - {kind: curve, length_m: 40, radius_m: 600, cant_mm: 100, direction: left}
      irregularity: {kind: none}
    adhesion: {default: wet}
    sensors: {rate_hz: 200, noise_scale: 1.0}
    """)


@pytest.fixture
def short_scenario(tmp_path):
    path = tmp_path / "short_curve.yaml"
    path.write_text(SHORT)
    return path


def test_offline_run_writes_a_bag_rosbags_reads(tmp_path, short_scenario):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    from rail_adhesion.scenario.loader import load_scenario
    from rail_adhesion.sim.dynamics import Simulator

    out = tmp_path / "bag"
    result = subprocess.run([str(INSTALL_LIB / "rail-adhesion"), "run", str(short_scenario),
                             "--engine", "offline", "--out", str(out)],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    assert (out / "metadata.yaml").is_file()

    scenario = load_scenario(short_scenario)
    truth = Simulator.from_scenario(scenario).run()
    n = len(truth)
    assert n == 1 + round(80.0 / 25.0 * 200)  # samples at k/rate from x = 0 to the track end

    with AnyReader([out], default_typestore=get_typestore(Stores.ROS2_KILTED)) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        for topic in ("/wheelset/imu", "/bogie/imu", "/suspension/deflection",
                      "/train/position", "/sim/ground_truth", "/adhesion/creep_forces"):
            assert counts[topic] == n, topic
        assert counts["/adhesion/state"] > 0 and "/adhesion/events" in counts
        gt = next(c for c in reader.connections if c.topic == "/sim/ground_truth")
        recorded = [reader.deserialize(raw, gt.msgtype) for _, _, raw in reader.messages([gt])]
    forces = np.array([m.lateral_force_n for m in recorded])
    np.testing.assert_allclose(forces, truth.lateral_force_n, rtol=0, atol=1e-9)
    assert {m.condition for m in recorded} == {1}  # WET everywhere
    # a left-hand curve: curvature negative in the curve body, lat/lon along the route
    assert recorded[-1].curvature_per_m == pytest.approx(-1.0 / 600.0)
    stamps = [m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for m in recorded]
    np.testing.assert_allclose(stamps, truth.t_s, atol=1e-9)


def test_offline_run_refuses_to_overwrite(tmp_path, short_scenario):
    out = tmp_path / "bag"
    out.mkdir()
    (out / "something").write_text("x")
    result = subprocess.run([str(INSTALL_LIB / "rail-adhesion"), "run", str(short_scenario),
                             "--engine", "offline", "--out", str(out)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2 and "not empty" in result.stderr


def test_bad_scenario_exit_2_names_key(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(SHORT.replace("radius_m: 600", "radius_m: 50"))
    result = subprocess.run([str(INSTALL_LIB / "rail-adhesion"), "run", str(bad),
                             "--engine", "offline", "--out", str(tmp_path / "o")],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    (line,) = result.stderr.strip().splitlines()
    assert "radius_m" in line and "Traceback" not in result.stderr
