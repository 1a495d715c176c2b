"""The end of the stream on the installed node processes (docs/reliability.md "Hangs").

Two faults a deployed graph meets, each case bounded in time:

- **Lost messages.** A producer announces more than arrives (a sensor message lost on the
  way under load): the consumers wait :data:`GRACE_S` (``end_idle_s``) at most for them after
  the producer's end, then end, report the loss per topic on /diagnostics (the recorder's
  last status in the bag itself) and close a complete bag. SIGINT or SIGTERM during that
  wait ends the process at once, the bag complete.
- **A killed node.** SIGKILL of the estimator, the detector or the simulator: the others
  notice within ``LOST_AFTER_S`` (10 s), end without it and report it; the bag is complete.

"Complete" is checked with independent readers: the ``mcap`` library (summary, every
message) and ``rosbags`` (metadata.yaml).
"""

from __future__ import annotations

import os
import signal
import subprocess
import textwrap
import time
from pathlib import Path

import pytest
from conftest import INSTALL_LIB, sensor_publishers, sensor_ros_message

from rail_adhesion.io import topics

pytestmark = pytest.mark.ros

GRACE_S = 10.0  # end_idle_s of the packaged configuration (config/*.yaml)
LOST_AFTER_S = 10.0  # rail_adhesion.ros.stream.LOST_AFTER_S (stated in docs/reliability.md)
SLACK_S = 15.0  # start-up of a check, a status on its way, a loaded 2-core machine
SENSORS = ("/train/position", "/wheelset/imu", "/bogie/imu", "/suspension/deflection")
SHORT = 5  # messages per sensor topic announced and never sent

SCENARIO = textwrap.dedent("""\
    name: end_of_stream
    seed: 5
    speed_mps: 20.0
    track:
      sections:
        - {kind: straight, length_m: 60}
        - {kind: curve, length_m: 60, radius_m: 800, cant_mm: 60, direction: left}
    adhesion: {default: dry}
    sensors: {rate_hz: 100, noise_scale: 1.0}
    """)


@pytest.fixture(scope="module")
def scenario(tmp_path_factory):
    from rail_adhesion.scenario.loader import load_scenario

    path = tmp_path_factory.mktemp("end_of_stream") / "end_of_stream.yaml"
    path.write_text(SCENARIO)
    return load_scenario(path)


class Nodes:
    """Node executables as processes of the test; whatever is left is killed at the end.

    A node has ended its stream when it has announced its end on /pipeline/status (estimator
    and detector stay up, ready for SIGINT, as under `run --processes`) or exited (simulator
    and recorder exit once done)."""

    def __init__(self, ros_graph) -> None:
        from rail_adhesion.ros.stream import StreamMonitor

        self.graph = ros_graph
        self.monitor = StreamMonitor(ros_graph.node("end_of_stream_observer"), "observer")
        self.procs: dict[str, subprocess.Popen] = {}
        self.ended_at: dict[str, float] = {}
        self.logs: dict[str, str] = {}

    def start(self, name: str, *params: str) -> subprocess.Popen:
        args = [x for p in params for x in ("-p", p)]
        proc = subprocess.Popen([str(INSTALL_LIB / name), "--ros-args", *args],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                env=os.environ.copy())
        self.procs[name] = proc
        return proc

    def poll(self) -> None:
        for name, proc in self.procs.items():
            if name not in self.ended_at and (proc.poll() is not None
                                              or self.monitor.finished(name)):
                self.ended_at[name] = time.monotonic()

    def wait(self, names, deadline: float) -> bool:
        """Until every node of ``names`` has ended its stream (or the deadline)."""
        while time.monotonic() < deadline:
            self.poll()
            if all(n in self.ended_at for n in names):
                return True
            self.graph.spin_until(lambda: False, timeout_s=0.1)
        return False

    def interrupt(self, limit_s: float = 15.0) -> None:
        """SIGINT to the estimator and the detector (which stay up after their end); every
        node must then exit with 0 within ``limit_s`` (simulator and recorder on their own)."""
        for name, proc in self.procs.items():
            if name in ("estimator", "detector") and proc.poll() is None:
                proc.send_signal(signal.SIGINT)
        for name, proc in self.procs.items():
            proc.wait(timeout=limit_s)
            assert proc.returncode in (0, -signal.SIGKILL), (name, self.output(name))

    def output(self, name: str) -> str:
        proc = self.procs[name]
        if proc.poll() is None:
            return ""
        if name not in self.logs:
            self.logs[name] = proc.communicate()[0]
        return self.logs[name]

    def report(self) -> str:
        """Each node's last output lines (the ones still running are killed first)."""
        self.close()
        return "\n".join(f"--- {name} ({proc.returncode}):\n" + "\n".join(
            self.logs.get(name, "").splitlines()[-15:]) for name, proc in self.procs.items())

    def close(self) -> None:
        for name, proc in self.procs.items():
            if proc.poll() is None:
                proc.kill()
                proc.wait(timeout=30)
            self.output(name)


@pytest.fixture
def nodes(ros_graph):
    started = Nodes(ros_graph)
    try:
        yield started
    finally:
        started.close()


def _mcap_messages(bag: Path) -> dict[str, int]:
    """Messages per topic, read by the mcap library from the summary and by iterating."""
    from mcap.reader import make_reader

    (path,) = bag.glob("*.mcap")
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None  # a finished file
        counts: dict[str, int] = {}
        for _, channel, _ in reader.iter_messages():
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
    by_channel = {summary.channels[c].topic: n
                  for c, n in summary.statistics.channel_message_counts.items()}
    assert {t: n for t, n in by_channel.items() if n} == counts
    return counts


def _assert_complete(bag: Path) -> dict[str, int]:
    from rosbags.rosbag2 import Reader

    assert (bag / "metadata.yaml").is_file()
    counts = _mcap_messages(bag)
    with Reader(bag) as reader:  # metadata.yaml agrees with the file
        assert reader.message_count == sum(counts.values())
    return counts


def _last_status(bag: Path, node: str) -> tuple[int, str, dict[str, str]]:
    """The last /diagnostics status of ``node`` in the bag: (level, message, values)."""
    from rail_adhesion.io.bag import BagReader

    last = None
    for _, _, msg in BagReader(bag).messages([topics.DIAGNOSTICS.name]):
        for status in msg.status:
            if status.name == f"rail_adhesion/{node}":
                last = status
    assert last is not None, f"no status of {node} in the bag"
    return last.level[0], last.message, {kv.key: kv.value for kv in last.values}


# -- lost messages ---------------------------------------------------------------------------


def _feed_short(ros_graph, scenario, samples: int = 150):
    """A producer named simulator (the real stream logic) that sends ``samples`` stamps of
    the four sensor topics and announces :data:`SHORT` more of each; returns its stream and
    the monotonic time its end went out."""
    from rail_adhesion.pipeline.engine import run_offline, sensor_messages
    from rail_adhesion.ros.stream import ProducerStream

    tester = ros_graph.node("simulator")
    pubs = sensor_publishers(tester)
    by_topic = dict(zip(sorted(pubs), SENSORS, strict=True))  # stage kinds in topic order
    stream = ProducerStream(tester, {by_topic[k]: p for k, p in pubs.items()},
                            ["estimator", "detector", "recorder"], start_timeout_s=120,
                            linger_s=120, every=50)
    assert ros_graph.spin_until(lambda: stream.start() == stream.RUNNING, timeout_s=120), \
        "the consumers did not come up"
    run = run_offline(scenario)
    for k, group in enumerate(list(sensor_messages(run.simulation))[:samples]):
        for m in group:
            pubs[m.kind].publish(sensor_ros_message(m, scenario.track))
            stream.reporter.count(by_topic[m.kind], m.t_ns)
        if k % 10 == 0:
            ros_graph.spin_until(lambda: False, timeout_s=0.02)  # statuses, flow
    for topic in SENSORS:  # announced, never sent: lost on the way
        stream.reporter.count(topic, n=SHORT)
    stream.end()
    return stream, time.monotonic()


def _consumers(nodes, scenario, out: Path, **recorder) -> None:
    path = str(scenario.source_path)
    nodes.start("estimator", f"scenario:={path}")
    nodes.start("detector", f"scenario:={path}")
    nodes.start("recorder", f"output:={out}", f"scenario:={path}",
                *(f"{k}:={v}" for k, v in recorder.items()))


def test_lost_messages_end_within_the_grace_time_and_are_reported(ros_graph, nodes,
                                                                   scenario, tmp_path):
    from rail_adhesion.io.bag import BagReader
    from rail_adhesion.reporting.summary import stream_losses

    out = tmp_path / "bag"
    _consumers(nodes, scenario, out)
    _, ended = _feed_short(ros_graph, scenario)
    assert nodes.wait(["estimator", "detector", "recorder"], ended + GRACE_S + SLACK_S), \
        f"still running {GRACE_S + SLACK_S:.0f} s after the producer's end\n{nodes.report()}"
    for name in ("estimator", "detector", "recorder"):
        # the grace time, not twice it: each waits for its own missing topics only
        assert GRACE_S - 1.0 < nodes.ended_at[name] - ended < GRACE_S + SLACK_S, name
    assert nodes.ended_at["recorder"] - nodes.ended_at["estimator"] < 5.0
    print("lost messages: " + ", ".join(  # the measured times (pytest -s)
        f"{n} ended {nodes.ended_at[n] - ended:.1f} s after the producer's end"
        for n in ("estimator", "detector", "recorder")))
    nodes.interrupt()
    estimator_log = nodes.output("estimator")
    assert "missing" in estimator_log and "'/suspension/deflection': 5" in estimator_log
    counts = _assert_complete(out)
    assert all(counts[t] == 150 for t in SENSORS)
    assert counts[topics.CREEP_FORCES.name] > 0
    for node in ("estimator", "recorder"):  # both lost 5 of each sensor topic
        level, message, values = _last_status(out, node)
        assert level == 1, message  # WARN: the data that arrived is good
        assert values["missing_messages"] == str(4 * SHORT)
        assert all(values[f"missing.{t}"] == str(SHORT) for t in SENSORS)
    losses = stream_losses(BagReader(out))
    assert [line.split(":")[0] for line in losses] == ["estimator", "recorder"]


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_signal_during_the_grace_time_ends_at_once(ros_graph, nodes, scenario, tmp_path,
                                                     sig):
    out = tmp_path / "bag"
    _consumers(nodes, scenario, out, end_idle_s=120.0)  # a long wait, to be cut short
    _feed_short(ros_graph, scenario, samples=60)
    ros_graph.spin_until(lambda: False, timeout_s=2.0)  # the consumers are waiting now
    nodes.poll()
    assert "recorder" not in nodes.ended_at
    signalled = time.monotonic()
    for proc in nodes.procs.values():
        proc.send_signal(sig)
    for name, proc in nodes.procs.items():  # exited: the signal ends the wait, at once
        try:
            proc.wait(timeout=max(0.0, signalled + SLACK_S - time.monotonic()))
        except subprocess.TimeoutExpired:
            pytest.fail(f"{name} did not exit on the signal\n{nodes.report()}")
        assert proc.returncode == 0, (name, nodes.output(name))
    counts = _assert_complete(out)
    assert all(counts[t] == 60 for t in SENSORS)


# -- a killed node ---------------------------------------------------------------------------


def _graph(nodes, scenario, out: Path) -> None:
    """The four nodes as `run --processes` starts them; the simulator at real-time pace, so
    that the run lasts long enough (≈ 6 s of sensor time at 1x) for a kill mid-run."""
    path = str(scenario.source_path)
    _consumers(nodes, scenario, out)
    nodes.start("simulator", f"scenario:={path}", "pace:=realtime")


def _wait_for_stream(out: Path, limit_s: float = 120.0) -> None:
    deadline = time.monotonic() + limit_s
    while time.monotonic() < deadline:
        files = list(out.glob("*.mcap")) if out.is_dir() else []
        if files and files[0].stat().st_size > 60_000:  # a few chunks: the run is under way
            return
        time.sleep(0.1)
    pytest.fail("the run did not start in time")


@pytest.mark.parametrize("victim", ["estimator", "detector", "simulator"])
def test_sigkill_of_a_node_the_rest_end_and_report_it(nodes, scenario, tmp_path, victim):
    out = tmp_path / "bag"
    _graph(nodes, scenario, out)
    _wait_for_stream(out)
    nodes.poll()
    assert not nodes.ended_at, "the run ended before the kill"
    nodes.procs[victim].send_signal(signal.SIGKILL)
    killed = time.monotonic()
    rest = [n for n in ("simulator", "estimator", "detector", "recorder") if n != victim]
    run_left_s = scenario.duration_s  # at most what the simulator still has to send
    limit = killed + run_left_s + LOST_AFTER_S + GRACE_S + SLACK_S
    assert nodes.wait(rest, limit), (
        f"not ended {limit - killed:.0f} s after SIGKILL of the {victim}: "
        f"{[n for n in rest if n not in nodes.ended_at]}\n{nodes.report()}")
    print(f"SIGKILL of the {victim}: " + ", ".join(  # the measured times (pytest -s)
        f"{n} ended {nodes.ended_at[n] - killed:.1f} s after" for n in rest))
    nodes.interrupt()
    assert nodes.procs[victim].returncode == -signal.SIGKILL
    counts = _assert_complete(out)
    assert counts.get("/train/position", 0) > 0
    # who lost it says so: its consumers (lost producer) and its producer (lost consumer)
    reporters = {"estimator": ("detector", "recorder"), "detector": ("recorder",),
                 "simulator": ("estimator", "recorder")}[victim]
    for node in reporters:
        level, message, values = _last_status(out, node)
        assert level == 2 and victim in values["lost_producers"], (node, message)
    if victim != "simulator":  # the simulator stops waiting for it, and says so
        assert f"consumer {victim} silent" in nodes.output("simulator")


def test_the_loss_is_one_warning_line_of_at_most_300_characters(capsys):
    from rail_adhesion.cli.run import warn_losses

    warn_losses("run", [])
    assert capsys.readouterr().err == ""
    many = [f"node{k}: {k} announced message(s) never arrived (/wheelset/imu {k})"
            for k in range(50)]
    warn_losses("run", many)
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 1 and len(lines[0]) <= 300
    assert lines[0].startswith("rail-adhesion run: warning: incomplete stream: node0: 0 ")
