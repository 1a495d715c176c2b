"""Bags in the rosbag2 layout: written by BagWriter, read back by our reader and by rosbags."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from rail_adhesion.io import topics
from rail_adhesion.io.bag import BagError, BagReader, BagWriter, full_msg_definition

pytestmark = pytest.mark.ros


def _write_sample_bag(directory: Path, n: int = 20) -> None:
    from rail_adhesion_msgs.msg import GroundTruth, SuspensionDeflection
    from sensor_msgs.msg import Imu

    with BagWriter(directory) as bag:
        for i in range(n):
            t_ns = 1_000_000_000 + i * 2_000_000
            imu = Imu()
            imu.header.stamp.sec, imu.header.stamp.nanosec = divmod(t_ns, 1_000_000_000)
            imu.angular_velocity.z = 0.001 * i
            bag.write_message(topics.WHEELSET_IMU.name, t_ns, imu)
            deflection = SuspensionDeflection(lateral_m=1e-4 * i, yaw_rad=-1e-5 * i)
            bag.write_message(topics.SUSPENSION.name, t_ns, deflection)
            truth = GroundTruth(chainage_m=0.06 * i, condition=GroundTruth.LOW)
            truth.left.force_y_n = 10.0 * i
            bag.write_message(topics.GROUND_TRUTH.name, t_ns, truth)


def test_schema_text_holds_every_nested_definition():
    text = full_msg_definition("rail_adhesion_msgs/msg/GroundTruth")
    for nested in ("MSG: std_msgs/Header", "MSG: builtin_interfaces/Time",
                   "MSG: rail_adhesion_msgs/WheelContact"):
        assert nested in text
    assert text.count("MSG: rail_adhesion_msgs/WheelContact") == 1  # emitted once, used twice


def test_round_trip_own_reader(tmp_path):
    bag_dir = tmp_path / "run"
    _write_sample_bag(bag_dir)
    meta = yaml.safe_load((bag_dir / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["storage_identifier"] == "mcap" and meta["message_count"] == 60
    counts = {t["topic_metadata"]["name"]: t["message_count"]
              for t in meta["topics_with_message_count"]}
    assert counts == {"/wheelset/imu": 20, "/suspension/deflection": 20, "/sim/ground_truth": 20}

    for path in (bag_dir, bag_dir / meta["relative_file_paths"][0]):  # directory and bare .mcap
        reader = BagReader(path)
        assert reader.topics["/sim/ground_truth"] == "rail_adhesion_msgs/msg/GroundTruth"
        truths = [m for t, _, m in reader.messages(["/sim/ground_truth"])]
        assert [m.left.force_y_n for m in truths] == [10.0 * i for i in range(20)]
        assert all(m.condition == 2 for m in truths)


def test_independent_reader_rosbags(tmp_path):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    bag_dir = tmp_path / "run"
    _write_sample_bag(bag_dir)
    with AnyReader([bag_dir], default_typestore=get_typestore(Stores.ROS2_KILTED)) as reader:
        by_topic = {c.topic: c for c in reader.connections}
        assert by_topic["/wheelset/imu"].msgtype == "sensor_msgs/msg/Imu"
        assert by_topic["/suspension/deflection"].msgtype == (
            "rail_adhesion_msgs/msg/SuspensionDeflection")
        for connection in reader.connections:
            qos = connection.ext.offered_qos_profiles
            assert qos and qos[0].reliability.name == "RELIABLE", connection.topic
        lateral = [reader.deserialize(raw, c.msgtype).lateral_m
                   for c, _, raw in reader.messages([by_topic["/suspension/deflection"]])]
    assert lateral == pytest.approx([1e-4 * i for i in range(20)])


@pytest.mark.parametrize("content", [None, b"", b"\x00garbage" * 100])
def test_bad_bags_raise_bag_error(tmp_path, content):
    path = tmp_path / "bad.mcap"
    if content is not None:
        path.write_bytes(content)
    with pytest.raises(BagError):
        BagReader(path)


def _packaged_scenarios() -> list[Path]:
    root = Path(__file__).resolve().parents[1] / "config" / "scenarios"
    return sorted(root.glob("*.yaml")) + sorted((root / "suite").glob("*.yaml"))


@pytest.mark.parametrize("path", _packaged_scenarios(), ids=lambda p: p.stem)
def test_libyaml_emitter_writes_the_python_emitters_text(path, tmp_path):
    """dump_yaml (libyaml's emitter where available) gives yaml.safe_dump's text, byte for
    byte, on what a bag stores: a packaged scenario made self-contained, every file it names,
    and a bag's metadata.yaml with that scenario's run information."""
    from rail_adhesion.io.bag import dump_yaml, scenario_files
    from rail_adhesion.scenario.loader import load_scenario

    scenario = load_scenario(path)
    raw = yaml.safe_load(scenario_files(scenario)["scenario.yaml"])
    assert dump_yaml(raw) == yaml.safe_dump(raw, sort_keys=False)
    assert dump_yaml(dict(scenario.raw)) == yaml.safe_dump(dict(scenario.raw), sort_keys=False)
    bag = BagWriter(tmp_path / "bag")
    try:
        for topic in (*topics.SIMULATOR_TOPICS, *topics.ESTIMATE_TOPICS):
            bag.add_topic(topic)
        bag.add_run_info({"scenario_name": scenario.name, "note": "§ µ — ünïcode"})
        meta = bag.metadata()
    finally:
        bag.close()
    assert dump_yaml(meta) == yaml.safe_dump(meta, sort_keys=False)
    assert (tmp_path / "bag" / "metadata.yaml").read_text() == yaml.safe_dump(
        meta, sort_keys=False)
