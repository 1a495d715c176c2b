"""/train/fix: the reported position as sensor_msgs/msg/NavSatFix, read by an independent
reader (rosbags) from an offline run's bag."""

from __future__ import annotations

import math
import textwrap

import numpy as np

SHORT = textwrap.dedent("""\
    name: fix_check
    seed: 3
    speed_mps: 25.0
    track:
      geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
      sections:
        - {kind: straight, length_m: 40}
        - {kind: transition, length_m: 20}
        - {kind: curve, length_m: 40, radius_m: 600, cant_mm: 100, direction: left}
      irregularity: {kind: none}
    adhesion: {default: dry}
    sensors: {rate_hz: 100, noise_scale: 1.0}
    """)


def test_offline_bag_carries_the_position_as_a_navsatfix(tmp_path):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    from rail_adhesion.pipeline.engine import run_offline
    from rail_adhesion.pipeline.recording import record_pipeline
    from rail_adhesion.scenario.loader import load_scenario

    path = tmp_path / "fix.yaml"
    path.write_text(SHORT)
    record_pipeline(tmp_path / "bag", run_offline(load_scenario(path)))
    with AnyReader([tmp_path / "bag"],
                   default_typestore=get_typestore(Stores.ROS2_KILTED)) as reader:
        by_topic = {c.topic: c for c in reader.connections}
        assert by_topic["/train/fix"].msgtype == "sensor_msgs/msg/NavSatFix"

        def read(topic):
            c = by_topic[topic]
            return [(t, reader.deserialize(raw, c.msgtype)) for _, t, raw in reader.messages([c])]

        fixes, positions = read("/train/fix"), read("/train/position")
    assert len(fixes) == len(positions) > 0
    assert [t for t, _ in fixes] == [t for t, _ in positions]  # log time = header stamp
    lat = np.array([m.latitude for _, m in fixes])
    lon = np.array([m.longitude for _, m in fixes])
    np.testing.assert_array_equal(lat, [m.latitude_deg for _, m in positions])
    np.testing.assert_array_equal(lon, [m.longitude_deg for _, m in positions])
    # heading east from the origin: the first fix is at it, 100 m on lies east
    assert lat[0] == 52.765 and lon[0] == -1.23 and lon[-1] > lon[0] + 1e-3
    first = fixes[0][1]
    assert math.isnan(first.altitude)  # "quiet NaN if no altitude is available"
    assert first.status.status == 0 and first.status.service == 1  # STATUS_FIX, SERVICE_GPS
    var = positions[0][1].chainage_variance_m2
    assert list(first.position_covariance) == [var, 0, 0, 0, var, 0, 0, 0, 0]
    assert first.position_covariance_type == 2  # COVARIANCE_TYPE_DIAGONAL_KNOWN
    assert first.header.frame_id == "map"


def test_two_identical_offline_runs_give_byte_identical_bags(tmp_path):
    """No unset CDR padding (nor anything else run-dependent) in an offline bag."""
    from rail_adhesion.pipeline.engine import run_offline
    from rail_adhesion.pipeline.recording import record_pipeline
    from rail_adhesion.scenario.loader import load_scenario

    path = tmp_path / "fix.yaml"
    path.write_text(SHORT.replace("adhesion: {default: dry}", "adhesion: {default: dry, "
                                  "patches: [{start_m: 60, end_m: 90, condition: low}]}"))
    bags = []
    for side in ("a", "b"):
        out = tmp_path / side / "run"
        record_pipeline(out, run_offline(load_scenario(path)))
        bags.append(out)
    a, b = ((bag / "run_0.mcap").read_bytes() for bag in bags)
    assert len(a) > 10_000 and a == b
    assert (bags[0] / "metadata.yaml").read_text() == (bags[1] / "metadata.yaml").read_text()


def test_imu_marks_what_it_does_not_measure(tmp_path):
    """REP 145 / sensor_msgs/Imu: no orientation → orientation_covariance[0] = -1; the axes
    not measured carry a huge variance, the measured ones the sensor's own."""
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    from rail_adhesion.pipeline.engine import simulate
    from rail_adhesion.pipeline.recording import record_simulation
    from rail_adhesion.scenario.loader import load_scenario

    path = tmp_path / "fix.yaml"
    path.write_text(SHORT)
    record_simulation(tmp_path / "bag", simulate(load_scenario(path)))
    with AnyReader([tmp_path / "bag"],
                   default_typestore=get_typestore(Stores.ROS2_KILTED)) as reader:
        c = next(c for c in reader.connections if c.topic == "/wheelset/imu")
        m = reader.deserialize(next(reader.messages([c]))[2], c.msgtype)
    assert m.orientation_covariance[0] == -1.0
    gyro, accel = np.reshape(m.angular_velocity_covariance, (3, 3)), np.reshape(
        m.linear_acceleration_covariance, (3, 3))
    assert gyro[0, 0] >= 1e6 and gyro[1, 1] >= 1e6 and 0 < gyro[2, 2] < 1.0  # yaw rate only
    assert accel[0, 0] >= 1e6 and accel[2, 2] >= 1e6 and 0 < accel[1, 1] < 1.0  # lateral only
