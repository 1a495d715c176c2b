"""The pipeline on a real ROS 2 graph: engines agree, nothing is lost, replay reproduces.

The scenario is short (150 m at 200 Hz, 1201 samples) so that the whole file runs in well under
a minute; the ROS engine runs the four nodes in one process, and once as separate processes. Its
odometry reads 1.5 % long and its fixes have 3 m of noise, so the detector's outputs are placed
by the train's position (docs/estimator.md §7.14) on both engines.
"""

from __future__ import annotations

import subprocess
import textwrap

import numpy as np
import pytest
from conftest import INSTALL_LIB

from rail_adhesion.io.bag import BagReader, read_run_info

pytestmark = pytest.mark.ros

SCENARIO = textwrap.dedent("""\
    name: short_curve_patch
    seed: 3
    speed_mps: 25.0
    track:
      geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
      sections:
        - {kind: straight, length_m: 40}
        - {kind: transition, length_m: 30}
        - {kind: curve, length_m: 80, radius_m: 600, cant_mm: 100, direction: left}
      irregularity: {kind: psd, level: low}
    adhesion:
      default: dry
      patches:
        - {start_m: 100, end_m: 140, condition: low}
    sensors: {rate_hz: 200, noise_scale: 1.0}
    positioning: {odometry_scale_error: 0.015, gnss_noise_m: 3.0}
    """)
N_SAMPLES = 1 + round(150.0 / 25.0 * 200)
SENSOR_TOPICS = ("/wheelset/imu", "/bogie/imu", "/suspension/deflection", "/train/position")


@pytest.fixture(scope="module")
def scenario_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("scenario") / "short_curve_patch.yaml"
    path.write_text(SCENARIO)
    return path


@pytest.fixture(scope="module")
def offline_bag(tmp_path_factory, scenario_path):
    from rail_adhesion.pipeline.engine import run_offline
    from rail_adhesion.pipeline.recording import record_pipeline
    from rail_adhesion.scenario.loader import load_scenario

    out = tmp_path_factory.mktemp("offline") / "bag"
    record_pipeline(out, run_offline(load_scenario(scenario_path)))
    return out


@pytest.fixture(scope="module")
def ros_bag(tmp_path_factory, scenario_path):
    from rail_adhesion.ros.engine import run_pipeline

    out = tmp_path_factory.mktemp("ros") / "bag"
    summary = run_pipeline(str(scenario_path), out, timeout_s=300)
    assert summary["samples"] == N_SAMPLES
    return out


def longitudinal_fields(m) -> tuple:
    """The longitudinal channel's fields of a CreepForceEstimate (NaN without a profile)."""
    return (m.longitudinal_speed_mps, m.longitudinal_acceleration_mps2, m.longitudinal_force_n,
            m.creepage_x, m.demand_force_n, float(m.wsp_active))


def _estimates(path):
    rows = [(t, m.chainage_m, m.lateral_force_n, m.yaw_moment_nm, m.creepage_y,
             m.creepage_x_left, *m.covariance, *longitudinal_fields(m))
            for _, t, m in BagReader(path).messages(["/adhesion/creep_forces"])]
    return np.array(rows, dtype=float)


def _detections(path):
    reader = BagReader(path)
    states = [(m.chainage_m, m.window_start_m, m.condition, *m.probabilities, m.excitation_ok,
               m.slope_ratio_lateral, m.slope_ratio_longitudinal, m.flange_contact)
              for _, _, m in reader.messages(["/adhesion/state"])]
    events = [(m.event_id, m.status, m.condition, m.start_chainage_m, m.end_chainage_m,
               m.latitude_deg, m.longitude_deg)
              for _, _, m in reader.messages(["/adhesion/events"])]
    return np.array(states, dtype=float), events


def test_no_sample_lost_and_every_sample_reaches_the_estimator(ros_bag):
    counts = BagReader(ros_bag).message_counts
    for topic in (*SENSOR_TOPICS, "/sim/ground_truth"):
        assert counts[topic] == N_SAMPLES, topic
    # one estimate per sensor time stamp: every sample reached (and was applied by) the filter
    assert counts["/adhesion/creep_forces"] == N_SAMPLES


def test_ros_and_offline_engines_agree(ros_bag, offline_bag):
    ros, offline = _estimates(ros_bag), _estimates(offline_bag)
    assert ros.shape == offline.shape == (N_SAMPLES, 16)
    # the same filter arithmetic on both (the node's message path, the offline engine's
    # compiled whole-run path: kalman_kernel), so the same estimates bit for bit
    np.testing.assert_array_equal(ros, offline)
    (ros_states, ros_events), (off_states, off_events) = _detections(ros_bag), _detections(
        offline_bag)
    assert len(off_states) > 10
    np.testing.assert_allclose(ros_states, off_states, rtol=1e-6, atol=1e-9)
    assert ros_events == off_events


def _identification(path):
    return [(t, m.header.frame_id, m.lateral_stiffness_scale, m.lateral_stiffness_scale_std,
             m.yaw_stiffness_scale, m.yaw_stiffness_scale_std, m.stiffness_to_mass_per_s2,
             m.stiffness_to_mass_std_per_s2, m.offset_mps2, m.offset_std_mps2, m.blocks,
             m.usable, m.in_use)
            for _, t, m in BagReader(path).messages(["/estimator/identification"])]


def test_ros_engine_publishes_the_offline_identification(ros_bag, offline_bag):
    """/estimator/identification: the estimator node publishes one message per closed
    averaging block (estimator.md §7.12), the offline engine's messages field for field."""
    ros, offline = _identification(ros_bag), _identification(offline_bag)
    # 6 s of running in 0.5 s blocks: blocks close on the straight and in the curve body
    assert len(offline) >= 5
    assert [row[10] for row in offline] == sorted(row[10] for row in offline)
    _assert_same_identification(ros, offline)


def _assert_same_identification(ros, offline) -> None:
    """Field for field (the numbers bit for bit, NaN before the first fit in both)."""
    np.testing.assert_array_equal(np.array([r[2:10] for r in ros], dtype=float),
                                  np.array([r[2:10] for r in offline], dtype=float))
    assert [r[:2] + r[10:] for r in ros] == [r[:2] + r[10:] for r in offline]


def test_simulator_node_sends_the_offline_recorders_bytes(ros_bag, offline_bag):
    """Both engines encode the simulation topics with recording.simulation_rows: every sensor,
    position and ground-truth message is the same bytes, sample for sample."""
    names = [*SENSOR_TOPICS, "/sim/ground_truth"]
    ros = {t: [] for t in names}
    offline = {t: [] for t in names}
    for path, out in ((ros_bag, ros), (offline_bag, offline)):
        for topic, t_ns, data in BagReader(path).raw(names):
            out[topic].append((t_ns, bytes(data)))
    for topic in names:
        assert len(ros[topic]) == N_SAMPLES, topic
        assert sorted(ros[topic]) == sorted(offline[topic]), topic
    # the load-weigh signal: the same readings, one a second from the first stamp
    loads = [sorted((t, bytes(d)) for _, t, d in BagReader(path).raw(["/vehicle/axle_load"]))
             for path in (ros_bag, offline_bag)]
    assert loads[0] == loads[1] and loads[0][0][0] == 0


def test_bag_carries_its_scenario(ros_bag, offline_bag):
    for bag in (ros_bag, offline_bag):
        info = read_run_info(bag)
        assert info["scenario_name"] == "short_curve_patch"
        assert "radius_m: 600" in info["file:scenario.yaml"]


@pytest.mark.parametrize("form", ["directory", "mcap"])
def test_replay_reproduces_estimates_and_detections(tmp_path, offline_bag, form):
    bag = offline_bag if form == "directory" else next(offline_bag.glob("*.mcap"))
    out = tmp_path / "replayed"
    result = subprocess.run([str(INSTALL_LIB / "rail-adhesion"), "replay", str(bag),
                             "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-2000:]
    counts = BagReader(out).message_counts
    for topic in SENSOR_TOPICS:
        assert counts[topic] == N_SAMPLES
    replayed, recorded = _estimates(out), _estimates(offline_bag)
    np.testing.assert_array_equal(replayed, recorded)
    (states, events), (ref_states, ref_events) = _detections(out), _detections(offline_bag)
    np.testing.assert_allclose(states, ref_states, rtol=1e-9, atol=1e-9)
    assert events == ref_events


def test_nodes_as_separate_processes(tmp_path, scenario_path):
    out = tmp_path / "bag"
    result = subprocess.run([str(INSTALL_LIB / "rail-adhesion"), "run", str(scenario_path),
                             "--processes", "--out", str(out)],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    counts = BagReader(out).message_counts
    for topic in (*SENSOR_TOPICS, "/sim/ground_truth", "/adhesion/creep_forces"):
        assert counts[topic] == N_SAMPLES, topic


def test_simulator_process_and_the_other_nodes_composed(tmp_path, scenario_path, offline_bag):
    """The simulator in its own process, the estimator, detector and recorder in one node
    container (``container``): a complete bag with the offline engine's estimates bit for
    bit (the same code, whatever the layout)."""
    out = tmp_path / "bag"
    container = subprocess.Popen(
        [str(INSTALL_LIB / "container"), "--ros-args", "-p", f"output:={out}",
         "-p", f"scenario:={scenario_path}"], stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT, text=True)
    simulator = subprocess.Popen(
        [str(INSTALL_LIB / "simulator"), "--ros-args", "-p", f"scenario:={scenario_path}"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        output, _ = container.communicate(timeout=300)
        assert container.returncode == 0, output[-3000:]
        assert simulator.wait(timeout=60) == 0
    finally:
        for proc in (container, simulator):
            if proc.poll() is None:
                proc.kill()
                proc.communicate()
    counts = BagReader(out).message_counts
    for topic in (*SENSOR_TOPICS, "/sim/ground_truth", "/adhesion/creep_forces"):
        assert counts[topic] == N_SAMPLES, topic
    np.testing.assert_array_equal(_estimates(out), _estimates(offline_bag))


def test_replay_of_a_bag_without_scenario_is_refused(tmp_path):
    from rail_adhesion.io.bag import BagWriter

    with BagWriter(tmp_path / "bare") as bag:
        bag.add_topic("/wheelset/imu")
    result = subprocess.run([str(INSTALL_LIB / "rail-adhesion"), "replay", str(tmp_path / "bare"),
                             "--out", str(tmp_path / "o")], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 2
    assert "scenario" in result.stderr and "Traceback" not in result.stderr


def test_independent_reader_opens_every_topic_with_type_and_qos(ros_bag):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    expected = {
        "/wheelset/imu": ("sensor_msgs/msg/Imu", "VOLATILE"),
        "/bogie/imu": ("sensor_msgs/msg/Imu", "VOLATILE"),
        "/suspension/deflection": ("rail_adhesion_msgs/msg/SuspensionDeflection", "VOLATILE"),
        "/train/position": ("rail_adhesion_msgs/msg/TrackPosition", "VOLATILE"),
        "/train/fix": ("sensor_msgs/msg/NavSatFix", "VOLATILE"),
        "/sim/ground_truth": ("rail_adhesion_msgs/msg/GroundTruth", "VOLATILE"),
        "/diagnostics": ("diagnostic_msgs/msg/DiagnosticArray", "VOLATILE"),
        "/vehicle/axle_load": ("rail_adhesion_msgs/msg/AxleLoad", "VOLATILE"),
        "/adhesion/creep_forces": ("rail_adhesion_msgs/msg/CreepForceEstimate", "VOLATILE"),
        "/estimator/identification": ("rail_adhesion_msgs/msg/SuspensionIdentification",
                                      "VOLATILE"),
        "/adhesion/state": ("rail_adhesion_msgs/msg/AdhesionState", "VOLATILE"),
        "/adhesion/events": ("rail_adhesion_msgs/msg/AdhesionEvent", "TRANSIENT_LOCAL"),
    }
    with AnyReader([ros_bag], default_typestore=get_typestore(Stores.ROS2_KILTED)) as reader:
        found = {}
        for connection in reader.connections:
            (qos,) = connection.ext.offered_qos_profiles
            found[connection.topic] = (connection.msgtype, qos.durability.name)
            assert qos.reliability.name == "RELIABLE", connection.topic
            # every message of every topic decodes with the schema stored in the bag
            decoded = [reader.deserialize(raw, connection.msgtype)
                       for _, _, raw in reader.messages([connection])]
            assert len(decoded) == connection.msgcount
        assert found == expected


def test_realtime_pace_never_runs_ahead_of_the_clock(tmp_path, scenario_path):
    from rail_adhesion.ros.engine import run_pipeline

    # 6 s of sensor time at 3x real time must take at least 2 s of wall time (a lower bound
    # only: a loaded machine may take longer, never shorter), and still lose nothing.
    summary = run_pipeline(str(scenario_path), tmp_path / "bag", pace="realtime",
                           real_time_factor=3.0, timeout_s=300)
    assert summary["seconds"] >= 0.9 * 6.0 / 3.0
    counts = BagReader(tmp_path / "bag").message_counts
    assert counts["/wheelset/imu"] == counts["/adhesion/creep_forces"] == N_SAMPLES


def _track_estimates(path):
    rows = [(t, m.source, m.chainage_m, m.curvature_per_m, m.cant_rad,
             m.onboard_curvature_per_m, m.onboard_cant_rad)
            for _, t, m in BagReader(path).messages(["/track/estimate"])]
    return np.array(rows, dtype=float)


def test_ros_run_without_track_database_gives_the_offline_runs_numbers(tmp_path, scenario_path):
    """``run --engine ros --no-track-database``: the estimator and detector nodes on the
    on-board track of the recorded stream give the offline engine's estimates bit for bit,
    its /track/estimate and /estimator/identification; the database's estimates differ."""
    from rail_adhesion.cli.main import main

    ros, offline = tmp_path / "ros", tmp_path / "offline"
    assert main(["run", str(scenario_path), "--no-track-database", "--out", str(ros)]) == 0
    assert main(["run", str(scenario_path), "--engine", "offline", "--no-track-database",
                 "--out", str(offline)]) == 0
    counts = BagReader(ros).message_counts
    for topic in (*SENSOR_TOPICS, "/sim/ground_truth", "/adhesion/creep_forces"):
        assert counts[topic] == N_SAMPLES, topic
    track = _track_estimates(ros)
    assert len(track) >= 140 and np.all(track[:, 1] == 2)  # a cell a metre, ON_BOARD
    np.testing.assert_array_equal(track, _track_estimates(offline))
    estimates = _estimates(ros)
    np.testing.assert_array_equal(estimates, _estimates(offline))
    assert len(_identification(ros)) >= 5
    _assert_same_identification(_identification(ros), _identification(offline))
    (states, events), (ref_states, ref_events) = _detections(ros), _detections(offline)
    np.testing.assert_allclose(states, ref_states, rtol=1e-6, atol=1e-9)
    assert events  # the low patch
    # no database, no positions: NaN latitude and longitude in both
    np.testing.assert_array_equal(np.array(events, float), np.array(ref_events, float))
    # the on-board curvature lags the database's in the transition: other forces there
    from rail_adhesion.pipeline.engine import run_offline
    from rail_adhesion.pipeline.recording import record_pipeline
    from rail_adhesion.scenario.loader import load_scenario

    record_pipeline(tmp_path / "db", run_offline(load_scenario(scenario_path)))
    assert not np.array_equal(estimates, _estimates(tmp_path / "db"))
