"""`rail-adhesion replay --engine offline`: the recorded bags of bags/ through estimator and
detector without DDS give the ROS replay's outputs; a batch of bags on local processes and on
a Dask LocalCluster (127.0.0.1) gives the same bags, and a failed input leaves the others."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from conftest import INSTALL_LIB

from rail_adhesion.cli.main import main
from rail_adhesion.io.bag import BagReader
from rail_adhesion.io.topics import ESTIMATE_TOPICS

BAGS = Path(__file__).resolve().parent.parent / "bags"
SENSOR_TOPICS = ("/wheelset/imu", "/bogie/imu", "/suspension/deflection", "/train/position")


def _estimates(path):
    rows = [(t, m.chainage_m, m.lateral_force_n, m.yaw_moment_nm, m.creepage_y,
             m.creepage_x_left, *m.covariance, *m.state, m.nis)
            for _, t, m in BagReader(path).messages(["/adhesion/creep_forces"])]
    return np.array(rows, dtype=float)


def _bank(path):
    rows = [(*m.response_log_likelihood, *m.response_nis)
            for _, _, m in BagReader(path).messages(["/adhesion/creep_forces"])]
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


@pytest.mark.ros
def test_offline_replay_gives_the_ros_replays_outputs(tmp_path):
    bag = BAGS / "low_patch"
    ros, offline = tmp_path / "ros", tmp_path / "offline"
    for out, extra in ((ros, []), (offline, ["--engine", "offline"])):
        result = subprocess.run([str(INSTALL_LIB / "rail-adhesion"), "replay", str(bag),
                                 "--out", str(out), *extra],
                                capture_output=True, text=True, timeout=600)
        assert result.returncode == 0, result.stderr[-2000:]
    a, b = BagReader(ros).message_counts, BagReader(offline).message_counts
    # the same topics and counts, but for the nodes' /diagnostics (no node runs offline)
    assert a.pop("/diagnostics", 0) > 0
    assert a == b
    assert all(a[topic] == BagReader(bag).message_counts[topic] for topic in SENSOR_TOPICS)
    # the filter: bit for bit; the response bank steps per sample on the node, in vectorised
    # products offline (1e-9 apart, docs/performance.md), and so the window probabilities
    np.testing.assert_array_equal(_estimates(offline), _estimates(ros))
    np.testing.assert_allclose(_bank(offline), _bank(ros), rtol=1e-9, atol=1e-9)
    (states, events), (ref_states, ref_events) = _detections(offline), _detections(ros)
    np.testing.assert_allclose(states, ref_states, rtol=1e-9, atol=1e-9)
    assert events == ref_events
    assert events  # the low patch: the comparison covers events


def _batch_outputs(out: Path) -> dict:
    return {p.name: (_estimates(p), _detections(p)[1], BagReader(p).message_counts)
            for p in sorted(out.iterdir())}


def test_replay_batch_on_processes_and_on_a_dask_local_cluster(tmp_path, capsys):
    distributed = pytest.importorskip("distributed")
    inputs = [str(BAGS / "dry_curve"), str(BAGS / "low_patch")]
    broken = tmp_path / "broken"
    broken.mkdir()
    (broken / "broken_0.mcap").write_bytes(b"not an mcap file")
    local = tmp_path / "local"
    # a failed input is reported (exit 1) and the other bags are replayed
    assert main(["replay", *inputs, str(broken), "--engine", "offline", "--out", str(local),
                 "--workers", "2"]) == 1
    err = capsys.readouterr().err
    assert "broken_0.mcap" in err and "failed: " in err
    assert sorted(p.name for p in local.iterdir()) == ["dry_curve", "low_patch"]
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  protocol="tcp://", host="127.0.0.1",
                                  dashboard_address="127.0.0.1:0") as cluster:
        remote = tmp_path / "dask"
        assert main(["replay", *inputs, "--engine", "offline", "--out", str(remote),
                     "--scheduler", cluster.scheduler_address]) == 0
    one = tmp_path / "one"
    assert main(["replay", *inputs, "--engine", "offline", "--out", str(one),
                 "--workers", "1"]) == 0
    a, b, c = _batch_outputs(local), _batch_outputs(remote), _batch_outputs(one)
    assert list(a) == list(b) == list(c) == ["dry_curve", "low_patch"]
    for name in a:
        np.testing.assert_array_equal(a[name][0], b[name][0])
        np.testing.assert_array_equal(a[name][0], c[name][0])
        assert a[name][1] == b[name][1] == c[name][1]
        assert a[name][2] == b[name][2] == c[name][2]
    assert a["low_patch"][1]  # events, so the comparison covers them
    shutil.rmtree(tmp_path / "local")


def _track_estimates(path):
    rows = [(t, m.source, m.chainage_m, m.curvature_per_m, m.cant_rad,
             m.onboard_curvature_per_m, m.onboard_cant_rad)
            for _, t, m in BagReader(path).messages(["/track/estimate"])]
    return np.array(rows, dtype=float)


def test_offline_replay_without_track_database_gives_the_runs_numbers(tmp_path):
    """``replay --no-track-database`` rebuilds κ and θ_c from the bag's own odometry and
    suspended-mass IMU, as ``run --no-track-database`` did from the same readings: the same
    estimates, states, events and /track/estimate; with the database the numbers differ."""
    scenario = Path(__file__).resolve().parent.parent / "config" / "scenarios" / \
        "left_curve_wet.yaml"
    run, replay, with_db = tmp_path / "run", tmp_path / "replay", tmp_path / "with_db"
    assert main(["run", str(scenario), "--engine", "offline", "--no-track-database",
                 "--out", str(run)]) == 0
    assert main(["replay", str(run), "--engine", "offline", "--no-track-database",
                 "--out", str(replay)]) == 0
    assert main(["replay", str(run), "--engine", "offline", "--out", str(with_db)]) == 0
    track = _track_estimates(replay)
    assert track.size and np.all(track[:, 1] == 2)  # TrackEstimate.ON_BOARD
    np.testing.assert_array_equal(track, _track_estimates(run))
    assert _track_estimates(with_db).size == 0
    np.testing.assert_array_equal(_estimates(replay), _estimates(run))
    (states, events), (ref_states, ref_events) = _detections(replay), _detections(run)
    np.testing.assert_array_equal(states, ref_states)
    assert events  # the Very Low patch
    # no database, no positions: latitude and longitude are NaN in both
    np.testing.assert_array_equal(np.array(events, float), np.array(ref_events, float))
    assert not np.array_equal(_estimates(with_db), _estimates(run))


def _identification(path):
    rows = [(t, m.lateral_stiffness_scale, m.lateral_stiffness_scale_std, m.yaw_stiffness_scale,
             m.yaw_stiffness_scale_std, m.stiffness_to_mass_per_s2,
             m.stiffness_to_mass_std_per_s2, m.offset_mps2, m.offset_std_mps2, m.blocks,
             m.usable, m.in_use)
            for _, t, m in BagReader(path).messages(["/estimator/identification"])]
    return np.array(rows, dtype=float)


@pytest.mark.ros
def test_ros_replay_without_track_database_gives_the_offline_replays_numbers(tmp_path):
    """``replay --no-track-database`` on the ROS engine: the estimator and detector nodes read
    κ and θ_c from the on-board estimate of the bag's own readings, as the offline replay
    does: the same estimates bit for bit, the same /track/estimate and
    /estimator/identification, the same states and events (positions unknown: NaN)."""
    bag = BAGS / "low_patch"
    ros, offline = tmp_path / "ros", tmp_path / "offline"
    assert main(["replay", str(bag), "--no-track-database", "--out", str(ros)]) == 0
    assert main(["replay", str(bag), "--engine", "offline", "--no-track-database",
                 "--out", str(offline)]) == 0
    a, b = BagReader(ros).message_counts, BagReader(offline).message_counts
    assert a.pop("/diagnostics", 0) > 0
    assert a == b
    track = _track_estimates(ros)
    assert track.size and np.all(track[:, 1] == 2)  # TrackEstimate.ON_BOARD
    np.testing.assert_array_equal(track, _track_estimates(offline))
    np.testing.assert_array_equal(_estimates(ros), _estimates(offline))
    np.testing.assert_allclose(_bank(ros), _bank(offline), rtol=1e-9, atol=1e-9)
    ident = _identification(ros)
    assert len(ident) >= 10  # one a 0.5 s block
    np.testing.assert_array_equal(ident, _identification(offline))
    (states, events), (ref_states, ref_events) = _detections(ros), _detections(offline)
    np.testing.assert_allclose(states, ref_states, rtol=1e-9, atol=1e-9)
    assert events  # the low patch
    # no database, no positions: the detector node read the on-board track too
    assert np.isnan(np.array(events, float)[:, 5:]).all()
    np.testing.assert_array_equal(np.array(events, float), np.array(ref_events, float))


def _channel_ids(path, topics) -> set[int]:
    from mcap.reader import make_reader

    with open(BagReader(path).path, "rb") as f:
        channels = make_reader(f).get_summary().channels
    return {i for i, c in channels.items() if c.topic in topics}


def _chunk_payloads(path, without: set[int] = frozenset()) -> set[bytes]:
    from mcap.reader import make_reader

    from rail_adhesion.io.mcap_reader import chunk_bytes

    reader = BagReader(path)
    with open(reader.path, "rb") as f:
        indexes = make_reader(f).get_summary().chunk_indexes
    return {chunk_bytes(reader.path, i)[0][9:] for i in indexes
            if not set(i.message_index_offsets) & without}


@pytest.mark.parametrize("source", ["engine", "ros"])
def test_replayed_bag_holds_the_input_messages_as_recorded(tmp_path, source):
    """The replayed topics of the output bag are the input's messages, byte for byte, in
    the same order (CRCs checked by the mcap library); a bag of the offline engine, whose
    sensor chunks hold nothing else, has them copied whole; a bag of the ROS recorder (topics
    interleaved with the estimates) mostly record by record."""
    from mcap.reader import make_reader


    if source == "engine":
        bag = tmp_path / "run"
        scenario = Path(__file__).resolve().parent.parent / "config" / "scenarios" / \
            "left_curve_wet.yaml"
        assert main(["run", str(scenario), "--engine", "offline", "--out", str(bag)]) == 0
    else:
        bag = BAGS / "low_patch"
    out = tmp_path / "replayed"
    assert main(["replay", str(bag), "--engine", "offline", "--out", str(out)]) == 0
    replayed = [x for x in (*SENSOR_TOPICS, "/train/fix", "/sim/ground_truth")
                if x in BagReader(bag).topics]
    for topic in replayed:
        assert list(BagReader(out).raw([topic])) == list(BagReader(bag).raw([topic]))
    with open(BagReader(out).path, "rb") as f:
        counted = sum(1 for _ in make_reader(f, validate_crcs=True).iter_messages())
    assert counted == sum(BagReader(out).message_counts.values())
    # the input's chunks without estimates (the replay writes those anew, and may write an
    # estimates-only chunk to the same bytes): an engine bag's sensor chunks are copied whole
    estimate_ids = _channel_ids(bag, {x.name for x in ESTIMATE_TOPICS})
    assert estimate_ids
    sensor_chunks = _chunk_payloads(bag, without=estimate_ids)
    if source == "engine":
        assert sensor_chunks & _chunk_payloads(out)
