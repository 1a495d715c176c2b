"""The installed recorder executable under real signals (docs/reliability.md).

A test node publishes a stamped IMU stream; once the recorder reports (on /pipeline/status)
that every message has arrived, it gets SIGINT, SIGTERM or SIGKILL. SIGINT/SIGTERM must leave
a complete bag (MCAP summary and metadata.yaml, read by the independent ``rosbags`` reader);
after SIGKILL, ``rail-adhesion reindex`` must recover all but at most the last second of log
time, as a prefix of what was sent.
"""

from __future__ import annotations

import signal
import subprocess

import pytest
from conftest import INSTALL_LIB

from rail_adhesion.io import messages as rm

pytestmark = pytest.mark.ros

RATE_HZ = 200
DURATION_S = 3.0
N = int(RATE_HZ * DURATION_S)
T0_NS = 5_000_000_000
STEP_NS = 1_000_000_000 // RATE_HZ
TOPIC = "/wheelset/imu"


def _record_then_signal(ros_graph, tmp_path, sig):
    from sensor_msgs.msg import Imu

    from rail_adhesion.ros.qos import qos_profile
    from rail_adhesion.ros.stream import StreamMonitor

    out = tmp_path / "bag"
    proc = subprocess.Popen(
        [str(INSTALL_LIB / "recorder"), "--ros-args", "-p", f"output:={out}",
         "-p", f"topics:=['{TOPIC}']", "-p", "producers:=['']", "-p", "flush_period_s:=1.0"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        tester = ros_graph.node("kill_tester")
        pub = tester.create_publisher(Imu, TOPIC, qos_profile("sensor"))
        monitor = StreamMonitor(tester, "kill_tester")
        assert ros_graph.wait_for_subscribers(pub, timeout_s=30), "recorder did not subscribe"
        for k in range(N):
            pub.publish(rm.imu_message(T0_NS + k * STEP_NS, "wheelset", 1e-3 * k, 0.0, 1e-6,
                                       1e-4))
            if k % 50 == 0:
                ros_graph.spin_until(lambda: False, timeout_s=0.01)
        assert ros_graph.spin_until(
            lambda: monitor.counts("recorder").get(TOPIC, 0) >= N, timeout_s=30)
        proc.send_signal(sig)
        output, _ = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    return proc.returncode, output, out


def _stamps(path):
    from rail_adhesion.io.bag import BagReader

    return [t for _, t, _ in BagReader(path).raw([TOPIC])]


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_interrupt_finishes_the_bag(ros_graph, tmp_path, sig):
    from rosbags.rosbag2 import Reader

    code, output, out = _record_then_signal(ros_graph, tmp_path, sig)
    assert code == 0, output
    assert (out / "metadata.yaml").is_file()
    with Reader(out) as reader:  # independent reader: metadata.yaml and the MCAP summary
        assert reader.message_count == N
        assert [c.msgcount for c in reader.connections] == [N]
    assert _stamps(out) == [T0_NS + k * STEP_NS for k in range(N)]


def test_sigkill_loses_at_most_one_second(ros_graph, tmp_path):
    from rail_adhesion.io.bag import BagError, BagReader

    code, _, out = _record_then_signal(ros_graph, tmp_path, signal.SIGKILL)
    assert code == -signal.SIGKILL
    assert not (out / "metadata.yaml").exists()
    with pytest.raises(BagError, match="reindex"):
        BagReader(out)
    result = subprocess.run([str(INSTALL_LIB / "rail-adhesion"), "reindex", str(out)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert "recovered" in result.stdout
    stamps = _stamps(out)
    expected = [T0_NS + k * STEP_NS for k in range(N)]
    assert stamps == expected[:len(stamps)]  # a prefix: nothing reordered or invented
    lost_s = (N - len(stamps)) / RATE_HZ
    assert lost_s <= 1.0, f"lost {lost_s} s of log time"
    assert (out / "metadata.yaml").is_file()
    assert any(p.suffix == ".damaged" for p in out.iterdir())


def test_reindex_of_a_truncated_offline_bag(tmp_path):
    """A complete bag cut at several points: reindex recovers a prefix, and says so."""
    from rail_adhesion.io.bag import BagReader, BagWriter, recover_bag

    src = tmp_path / "src"
    with BagWriter(src, chunk_size=10**9, flush_period_s=0.5) as bag:
        for k in range(N):
            bag.write_message(TOPIC, T0_NS + k * STEP_NS, rm.imu_message(
                T0_NS + k * STEP_NS, "wheelset", 0.0, 0.0, 0.0, 0.0))
    data = next(src.glob("*.mcap")).read_bytes()
    expected = [T0_NS + k * STEP_NS for k in range(N)]
    for i, fraction in enumerate((0.3, 0.6, 0.9)):
        cut = tmp_path / f"cut{i}.mcap"
        cut.write_bytes(data[:int(len(data) * fraction)])
        recovery = recover_bag(cut, tmp_path / f"rec{i}")
        stamps = [t for _, t, _ in BagReader(tmp_path / f"rec{i}").raw()]
        assert stamps == expected[:len(stamps)]
        assert recovery.message_count == len(stamps)
        assert recovery.stopped_by and recovery.lost_bytes > 0
        # 0.5 s chunks: at most one chunk (100 messages) beyond the cut is lost
        assert len(stamps) >= int(fraction * N) - 2 * RATE_HZ // 2
