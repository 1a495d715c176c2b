"""Batch CDR encoding (rail_adhesion.io.cdr): every encoded message decodes with rclpy to the
message the per-message conversions (rosidl objects, ros_messages) build — never compared as
bytes, padding is undefined in rclpy's output."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

pytestmark = pytest.mark.ros


def _same(a, b, path=""):
    """Field-by-field equality of two rosidl messages (NaN equals NaN)."""
    for name in a.get_fields_and_field_types():
        x, y = getattr(a, name), getattr(b, name)
        if hasattr(x, "get_fields_and_field_types"):
            _same(x, y, f"{path}{name}.")
        elif isinstance(x, str | bool | int):
            assert x == y, f"{path}{name}: {x!r} != {y!r}"
        else:
            xa, ya = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
            assert xa.shape == ya.shape, f"{path}{name}"
            assert np.array_equal(xa, ya, equal_nan=True), f"{path}{name}: {x} != {y}"


def test_imu_batch_decodes_to_the_per_message_conversion():
    from rclpy.serialization import deserialize_message
    from sensor_msgs.msg import Imu

    from rail_adhesion.io import cdr
    from rail_adhesion.io import messages as rm
    t_ns = [0, 2_000_000, 1_999_999_999, 3_000_000_001]
    gyro = [0.0, -1.5e-3, 2.0, math.pi]
    accel = [0.25, -9.81, 1e-300, -0.0]
    for frame in (rm.FRAME_WHEELSET, rm.FRAME_BOGIE):  # strings of different lengths
        template = rm.imu_message(0, frame, 0.0, 0.0, 1e-6, 4e-4)
        blobs = cdr.encode_batch(template, {**cdr.stamp_columns(t_ns),
                                            "angular_velocity.z": gyro,
                                            "linear_acceleration.y": accel}, len(t_ns))
        for k, blob in enumerate(blobs):
            expected = rm.imu_message(t_ns[k], frame, gyro[k], accel[k], 1e-6, 4e-4)
            _same(deserialize_message(blob, Imu), expected)


def test_nested_message_and_fixed_arrays_round_trip():
    from rail_adhesion_msgs.msg import GroundTruth, WheelContact
    from rclpy.serialization import deserialize_message

    from rail_adhesion.io import cdr
    template = GroundTruth()
    template.header.frame_id = "track"
    template.left = WheelContact(creepage_x=1.0)
    n = 3
    cols = {**cdr.stamp_columns([5, 6, 7]), "condition": np.array([0, 3, 255], np.uint8),
            "segment": [2, 1, 0], "right.normal_load_n": [1e5, 2e5, np.nan], "yaw_rad": [1, 2, 3]}
    for k, blob in enumerate(cdr.encode_batch(template, cols, n)):
        msg = deserialize_message(blob, GroundTruth)
        assert (msg.header.stamp.nanosec, msg.header.frame_id) == (5 + k, "track")
        assert (msg.condition, msg.segment) == ([0, 3, 255][k], [2, 1, 0][k])
        assert msg.left.creepage_x == 1.0 and msg.yaw_rad == k + 1
        assert np.array_equal(msg.right.normal_load_n, cols["right.normal_load_n"][k],
                              equal_nan=True)


def test_layout_size_matches_rclpy_serialisation():
    from rclpy.serialization import serialize_message

    from rail_adhesion.io import cdr
    from rail_adhesion.io import messages as rm
    template = rm.imu_message(0, rm.FRAME_BOGIE, 0.0, 0.0, 1.0, 1.0)
    assert cdr.CdrLayout(template).size == len(serialize_message(template))


def test_unknown_column_is_refused():
    from rail_adhesion.io import cdr
    from rail_adhesion.io import messages as rm
    with pytest.raises(KeyError):
        cdr.encode_batch(rm.deflection_message(0, 0.0, 0.0, 1.0, 1.0), {"lateral": [1.0]}, 1)


@pytest.fixture(scope="module")
def pipeline_run():
    from rail_adhesion.pipeline.engine import run_offline
    from rail_adhesion.scenario.loader import Scenario, load_scenario

    scenario = load_scenario(None)
    assert isinstance(scenario, Scenario)
    import dataclasses

    track = scenario.track
    from rail_adhesion.physics.track import Section, Track

    short = Track([Section("straight", 30.0)], track.rail_spacing_m, track.geo_origin,
                  track.irregularity_model)
    return run_offline(dataclasses.replace(scenario, track=short))


def test_recorded_offline_messages_decode_to_the_node_conversions(pipeline_run):
    """Every batch-encoded topic of the offline bag equals what the nodes publish
    (ros_messages conversions of the same values)."""
    from rail_adhesion_msgs.msg import (
        CreepForceEstimate,
        GroundTruth,
        SuspensionDeflection,
        TrackPosition,
    )
    from rclpy.serialization import deserialize_message
    from sensor_msgs.msg import Imu

    from rail_adhesion.io import messages as rm
    from rail_adhesion.io import topics
    from rail_adhesion.pipeline.recording import estimate_blobs, sample_stamps_ns, simulation_blobs

    sim = pipeline_run.simulation
    r, var, track = sim.readings, sim.sensor_variances, sim.scenario.track
    t_ns = sample_stamps_ns(sim)
    blobs = simulation_blobs(sim, t_ns)
    assert len(t_ns) > 100
    for k in range(0, len(t_ns), 37):
        t = t_ns[k]
        expected = {
            topics.WHEELSET_IMU.name: (Imu, rm.imu_message(
                t, rm.FRAME_WHEELSET, float(r["wheelset_gyro"][k]),
                float(r["wheelset_accelerometer"][k]), var["wheelset_gyro"],
                var["wheelset_accelerometer"])),
            topics.BOGIE_IMU.name: (Imu, rm.imu_message(
                t, rm.FRAME_BOGIE, float(r["bogie_gyro"][k]), float(r["bogie_accelerometer"][k]),
                var["bogie_gyro"], var["bogie_accelerometer"])),
            topics.SUSPENSION.name: (SuspensionDeflection, rm.deflection_message(
                t, float(r["suspension_lateral_deflection"][k]),
                float(r["suspension_yaw_deflection"][k]), var["suspension_lateral_deflection"],
                var["suspension_yaw_deflection"])),
            topics.POSITION.name: (TrackPosition, rm.position_message(
                t, float(r["odometry_chainage"][k]), float(r["odometry_speed"][k]), track,
                var["odometry_chainage"], var["odometry_speed"])),
            topics.GROUND_TRUTH.name: (GroundTruth, rm.truth_message(t, sim.truth.sample(k))),
        }
        for topic, (cls, msg) in expected.items():
            _same(deserialize_message(blobs[topic][k], cls), msg)
    est = pipeline_run.estimates
    for k, blob in enumerate(estimate_blobs(est)):
        expected = rm.estimate_message(est.estimates[k], int(est.t_ns[k]))
        _same(deserialize_message(blob, CreepForceEstimate), expected)
    # estimates after different last messages (a stream with a dropped sensor): one encoding
    # per sensor name, each message still in its place
    names = ["wheelset_gyro" if k % 3 == 0 else e.sensor for k, e in enumerate(est.estimates)]
    mixed = dataclasses.replace(
        est, sensor=names, _estimates=[dataclasses.replace(e, sensor=names[k])
                                       for k, e in enumerate(est.estimates)])
    for k, blob in enumerate(estimate_blobs(mixed)):
        msg = deserialize_message(blob, CreepForceEstimate)
        _same(msg, rm.estimate_message(mixed.estimates[k], int(est.t_ns[k])))
        assert msg.last_sensor == names[k]


def test_message_codecs_encode_and_decode_the_node_conversions(pipeline_run):
    """Every hot-path codec: the estimator's readers of the sensor topics read the builders'
    readings back from rclpy's bytes; the estimate codec's bytes decode (rclpy) to the message
    the builder makes, and it reads the builder's fields back from rclpy's own bytes, exactly."""
    from rail_adhesion_msgs.msg import CreepForceEstimate
    from rclpy.serialization import deserialize_message, serialize_message

    from rail_adhesion.io import messages as rm
    from rail_adhesion.io.cdr import stamp_values

    sim = pipeline_run.simulation
    track = sim.scenario.track
    est = pipeline_run.estimates
    for k in (0, len(sim.truth) // 2, len(sim.truth) - 1):
        t_ns = 1_700_000_000_123_456_789 + k
        st = stamp_values(t_ns)
        x, v = 12.5 + k, 30.25
        # the estimator's readers of the sensor topics: the two readings of the builders'
        # messages from rclpy's bytes and from the objects
        readers = [
            ("/wheelset/imu", (0.01 * k, -0.3),
             rm.imu_message(t_ns, rm.FRAME_WHEELSET, 0.01 * k, -0.3, 1e-6, 2e-3)),
            ("/bogie/imu", (-0.02, 0.5 * k),
             rm.imu_message(t_ns, rm.FRAME_BOGIE, -0.02, 0.5 * k, 3e-6, 4e-3)),
            ("/suspension/deflection", (1e-3, -2e-4),
             rm.deflection_message(t_ns, 1e-3, -2e-4, 1e-8, 2e-8)),
            ("/train/position", (x, v), rm.position_message(t_ns, x, v, track, 0.01, 0.02)),
        ]
        for topic, readings, msg in readers:
            codec = rm.reading_codec(topic)
            assert codec.decode(serialize_message(msg)) == (*st, *readings), topic
            assert codec.values_of(msg) == (*st, *readings), topic
        cases = [
            (CreepForceEstimate, rm.estimate_codec(est.estimates[k].sensor),
             rm.estimate_values(est.estimates[k]), rm.estimate_message(est.estimates[k], t_ns)),
        ]
        for cls, codec, values, expected in cases:
            _same(deserialize_message(codec.encode(*st, *values), cls), expected)
            # the node's form: the numbers flat, one pack per run of fields
            flat = codec.encode_flat(*st, *rm.estimate_numbers(est.estimates[k]))
            _same(deserialize_message(flat, cls), expected)
            assert flat == codec.encode(*st, *values)
            assert len(codec.sizes) == len(codec.fields)
            with pytest.raises(ValueError):
                codec.encode_flat(*st, *rm.estimate_numbers(est.estimates[k])[:-1])
            decoded = codec.decode(serialize_message(expected))
            assert decoded is not None, cls
            # the fallback for another layout reads the same fields from the rosidl object
            for got, want in zip(codec.values_of(expected), (*st, *values), strict=True):
                assert np.array_equal(np.asarray(got, float), np.asarray(want, float),
                                      equal_nan=True), (cls, got, want)
            for got, want in zip(decoded, (*st, *values), strict=True):
                assert np.array_equal(np.asarray(got, float), np.asarray(want, float),
                                      equal_nan=True), (cls, got, want)
        # the detector's reader: the same inputs as from the deserialised message
        blob = serialize_message(rm.estimate_message(est.estimates[k], t_ns))
        got = rm.estimate_inputs(rm.estimate_input_codec().decode(blob))
        msg = deserialize_message(blob, CreepForceEstimate)
        want = (msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec, msg.chainage_m,
                msg.lateral_force_n, msg.yaw_moment_nm, msg.creepage_y, msg.creepage_x_left,
                ((msg.covariance[0], msg.covariance[1]), (msg.covariance[2], msg.covariance[3])),
                tuple(msg.response_log_likelihood), tuple(msg.response_nis))

        def flat(t):
            return np.array([*t[:6], *np.ravel(t[6]), *t[7], *t[8]], dtype=float)

        assert np.array_equal(flat(got), flat(want), equal_nan=True)


def test_message_codec_refuses_another_layout():
    """Bytes of another layout before the fields (a longer frame id) are not decoded; a
    different trailing string (after the fields) is."""
    from rclpy.serialization import serialize_message

    from rail_adhesion.estimation.estimator import CreepForceEstimate as CoreEstimate
    from rail_adhesion.io import messages as rm

    codec = rm.reading_codec("/wheelset/imu")
    other = rm.imu_message(5, "wheelset_front", 0.1, 0.2, 1.0, 1.0)
    assert codec.decode(serialize_message(other)) is None
    assert codec.decode(b"\x00\x01\x00\x00") is None
    big_endian = bytearray(serialize_message(rm.imu_message(5, rm.FRAME_WHEELSET, 0, 0, 1, 1)))
    big_endian[1] = 0
    assert codec.decode(bytes(big_endian)) is None
    out = CoreEstimate(1.0, 2.0, "a_much_longer_sensor_name", 3.0, 4.0, np.eye(2), np.ones(8),
                       np.ones(8), 0.1, 0.2, np.zeros(1), 1.5, 1)
    values = rm.estimate_input_codec().decode(serialize_message(rm.estimate_message(out, 7)))
    assert values is not None and values[2:5] == (2.0, 3.0, 4.0)
    with pytest.raises(KeyError):
        rm.MessageCodec(other, ("no_such.field",))


def test_status_reader_reads_what_rclpy_serialises():
    """read_status (CdrReader, field by field) gives every StreamStatus field rclpy wrote, for
    strings and sequences of every length around the alignment boundaries; its own node's
    status is skipped; truncated or foreign bytes are refused (ValueError), not misread."""
    from rail_adhesion_msgs.msg import StreamStatus
    from rclpy.serialization import serialize_message

    from rail_adhesion.io.cdr import CdrReader
    from rail_adhesion.ros.stream import StatusView, read_status

    rng = np.random.default_rng(7)
    for case in range(200):
        n_topics = int(rng.integers(0, 7))
        name = "n" * int(rng.integers(1, 12))
        topics = ["/" + "t" * int(rng.integers(0, 9)) for _ in range(n_topics)]
        n_pub = int(rng.integers(0, n_topics + 1))
        msg = StreamStatus(node=name, finished=bool(case % 2), topics=topics,
                           counts=[int(c) for c in rng.integers(0, 2**63, n_topics)],
                           published_topics=topics[:n_pub],
                           subscriptions=[int(c) for c in rng.integers(0, 2**32, n_pub)],
                           publishers=[int(c) for c in rng.integers(0, 2**32, n_topics)])
        msg.header.stamp.sec = int(rng.integers(0, 2**31))
        msg.header.stamp.nanosec = int(rng.integers(0, 10**9))
        msg.header.frame_id = "f" * int(rng.integers(0, 6))
        data = serialize_message(msg)
        assert read_status(data) == StatusView.of_message(msg), case
        assert read_status(data, skip_node=name) is None
        with pytest.raises(ValueError):
            read_status(data[:len(data) - 1 - int(rng.integers(0, len(data) - 5))]
                        if n_topics or case % 3 else data[:20])
    with pytest.raises(ValueError, match="little-endian"):
        CdrReader(b"\x00\x00\x00\x00" + data[4:])
