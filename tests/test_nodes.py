"""Each node alone on a real ROS 2 graph, fed and read by a test node (no launch, no mocks).

The reference for each node is the offline engine run on the same scenario: the node must
give the same numbers as the core it adapts.
"""

from __future__ import annotations

import textwrap
import time

import numpy as np
import pytest
from conftest import sensor_publishers, sensor_ros_message

from rail_adhesion.io import messages as rm
from rail_adhesion.pipeline.stages import DEFLECTION as DEFLECTION_KIND

pytestmark = pytest.mark.ros

# 70 m of lead-in: the detector judges from start_up.settle_m (50 m, docs/estimator.md §7.13) on
SCENARIO = textwrap.dedent("""\
    name: node_test
    seed: 11
    speed_mps: 20.0
    track:
      sections:
        - {kind: straight, length_m: 70}
        - {kind: transition, length_m: 20}
        - {kind: curve, length_m: 40, radius_m: 500, cant_mm: 80, direction: right}
      irregularity: {kind: psd, level: low}
    adhesion: {default: dry, patches: [{start_m: 100, end_m: 120, condition: very_low}]}
    sensors: {rate_hz: 100, noise_scale: 1.0}
    """)


@pytest.fixture(scope="module")
def scenario(tmp_path_factory):
    from rail_adhesion.scenario.loader import load_scenario

    path = tmp_path_factory.mktemp("nodes") / "node_test.yaml"
    path.write_text(SCENARIO)
    return load_scenario(path)


@pytest.fixture(scope="module")
def offline(scenario):
    from rail_adhesion.pipeline.engine import run_offline

    return run_offline(scenario)


def _status(name, counts, finished, stamp_ns=0):
    from rail_adhesion_msgs.msg import StreamStatus

    msg = StreamStatus(node=name, finished=finished, topics=list(counts),
                       counts=[int(c) for c in counts.values()])
    msg.header.stamp = rm.stamp(stamp_ns)
    msg.header.frame_id = name
    return msg


def _status_publisher(node):
    from rail_adhesion_msgs.msg import StreamStatus

    from rail_adhesion.ros.qos import qos_profile

    return node.create_publisher(StreamStatus, "/pipeline/status", qos_profile("status"))


def _estimator_fed(ros_graph, scenario, offline, name):
    """An estimator node and a test node to feed it: (node, sensor publishers, status
    publisher, estimates received, diagnostics received), the load-weigh reading sent first,
    as the simulator sends it (the model takes it at the start)."""
    from diagnostic_msgs.msg import DiagnosticArray
    from rail_adhesion_msgs.msg import AxleLoad, CreepForceEstimate

    from rail_adhesion.ros.nodes.estimator import EstimatorNode
    from rail_adhesion.ros.qos import qos_profile

    node = ros_graph.add(EstimatorNode(ros_graph.context, {"scenario": str(scenario.source_path)}))
    tester = ros_graph.node(name)
    pubs = sensor_publishers(tester)
    status = _status_publisher(tester)
    got, diagnostics = [], []
    tester.create_subscription(CreepForceEstimate, "/adhesion/creep_forces", got.append,
                               qos_profile("stream"))
    tester.create_subscription(DiagnosticArray, "/diagnostics", diagnostics.append,
                               qos_profile("stream"))
    for pub in pubs.values():
        assert ros_graph.wait_for_subscribers(pub)
    assert ros_graph.spin_until(lambda: node.publisher.get_subscription_count() > 0)
    lw = offline.simulation.load_weigh
    load_pub = tester.create_publisher(AxleLoad, "/vehicle/axle_load", qos_profile("sensor"))
    assert ros_graph.wait_for_subscribers(load_pub)
    load_pub.publish(rm.axle_load_message(0, lw.load_n, lw.variance_n2))
    assert ros_graph.spin_until(lambda: node.stage.axle_load_n == lw.load_n, timeout_s=10)
    return node, pubs, status, got, diagnostics


def _assert_offline_estimates(got, offline) -> None:
    values = np.array([(m.lateral_force_n, m.yaw_moment_nm, m.creepage_y) for m in got])
    ref = offline.estimates
    expected = np.column_stack([ref.lateral_force_n, ref.yaw_moment_nm, ref.creepage_lateral])
    np.testing.assert_allclose(values, expected, rtol=1e-9, atol=1e-9)
    assert [rm.stamp_ns(m.header) for m in got] == ref.t_ns.tolist()


SENSOR_TOPIC_NAMES = ("/train/position", "/wheelset/imu", "/bogie/imu", "/suspension/deflection")


@pytest.mark.parametrize("order", ["canonical", "shuffled"])
def test_estimator_node_alone(ros_graph, scenario, offline, order):
    """The estimates of the offline engine, whether each stamp's topics arrive in canonical
    order (the node's in-order path) or shuffled, now and then interleaved with the next
    stamp's (the reorder buffer)."""
    import random

    from rail_adhesion.pipeline.engine import sensor_messages

    node, pubs, status, got, diagnostics = _estimator_fed(ros_graph, scenario, offline,
                                                          "estimator_tester")
    track = scenario.track
    rng = random.Random(3)
    n = 0
    held = None  # shuffled: a stamp's last message, sent after the next stamp's first one
    for group in sensor_messages(offline.simulation):
        if order == "shuffled":
            group = rng.sample(group, len(group))
        defer = order == "shuffled" and n % 7 == 3
        for m in group[:-1] if defer else group:
            if held is not None and held.kind == m.kind:  # each topic stays in order
                pubs[held.kind].publish(sensor_ros_message(held, track))
                held = None
            pubs[m.kind].publish(sensor_ros_message(m, track))
            if held is not None:
                pubs[held.kind].publish(sensor_ros_message(held, track))
                held = None
        if defer:
            held = group[-1]
        n += 1
        if n % 20 == 0:
            ros_graph.spin_until(lambda: False, timeout_s=0.05)  # let the node drain
    if held is not None:
        pubs[held.kind].publish(sensor_ros_message(held, track))
    status.publish(_status("simulator", dict.fromkeys(SENSOR_TOPIC_NAMES, n), finished=True))
    assert ros_graph.spin_until(lambda: len(got) >= n and node.finished, timeout_s=30)
    _assert_offline_estimates(got, offline)
    # health on /diagnostics: the node's processing rate and delay, level OK on a clean stream
    assert ros_graph.spin_until(lambda: any(
        st.name == "rail_adhesion/estimator" for d in diagnostics for st in d.status))
    last = [st for d in diagnostics for st in d.status if st.name == "rail_adhesion/estimator"][-1]
    values = {kv.key: kv.value for kv in last.values}
    assert {"rate_hz", "delay_ms_mean", "delay_ms_max"} <= set(values)
    assert float(values["delay_ms_max"]) >= 0.0 and last.level == b"\x00"


def test_estimator_waits_for_a_topic_held_up_in_transport(ros_graph, scenario, offline):
    """A reliable writer that repairs a lost sample holds back its topic's later samples
    (≈ 1 s, in order): the deflection of stamps 100–299 arrives only after the other topics
    of stamp 399, while the producer's status already counts it as sent. The estimator waits
    for it (not the 20 ms reorder window: the others would overtake it, its late messages
    would read as a backward time jump and a second of estimates would be lost) and gives
    the offline engine's estimates, none late, no restart."""
    from rail_adhesion.pipeline.engine import sensor_messages

    node, pubs, status, got, _ = _estimator_fed(ros_graph, scenario, offline, "transport_tester")
    track = scenario.track
    held, n = [], 0
    for group in sensor_messages(offline.simulation):
        for m in group:
            if m.kind == DEFLECTION_KIND and (100 <= n < 300 or held):
                held.append(m)  # sent, still in transport
            else:
                pubs[m.kind].publish(sensor_ros_message(m, track))
        if n == 399:
            for m in held:
                pubs[m.kind].publish(sensor_ros_message(m, track))
            held = []
        n += 1
        if n % 20 == 0:
            status.publish(_status("simulator", dict.fromkeys(SENSOR_TOPIC_NAMES, n),
                                   finished=False, stamp_ns=group[0].t_ns))
            ros_graph.spin_until(lambda: False, timeout_s=0.05)  # its checks run
    assert not held and n > 400
    status.publish(_status("simulator", dict.fromkeys(SENSOR_TOPIC_NAMES, n), finished=True,
                           stamp_ns=group[0].t_ns))
    assert ros_graph.spin_until(lambda: len(got) >= n and node.finished, timeout_s=30)
    _assert_offline_estimates(got, offline)
    assert node.buffer.late == 0 and node.stage.restarts == 0


def _detector_fed(ros_graph, scenario, offline, overrides=None, spin_after_s=0.0):
    """A detector node fed the offline engine's estimates (no /train/position), spun
    ``spin_after_s`` more before the estimator's finished status; (node, states, events,
    states received before that status)."""
    from rail_adhesion_msgs.msg import AdhesionEvent, AdhesionState, CreepForceEstimate

    from rail_adhesion.ros.nodes.detector import DetectorNode
    from rail_adhesion.ros.qos import qos_profile

    node = ros_graph.add(DetectorNode(ros_graph.context, {
        "scenario": str(scenario.source_path), **(overrides or {})}))
    tester = ros_graph.node("detector_tester")
    pub = tester.create_publisher(CreepForceEstimate, "/adhesion/creep_forces",
                                  qos_profile("stream"))
    status = _status_publisher(tester)
    states, events = [], []
    tester.create_subscription(AdhesionState, "/adhesion/state", states.append,
                               qos_profile("stream"))
    tester.create_subscription(AdhesionEvent, "/adhesion/events", events.append,
                               qos_profile("events"))
    assert ros_graph.wait_for_subscribers(pub)
    assert ros_graph.spin_until(lambda: node.states.get_subscription_count() > 0)
    est = offline.estimates
    for k, (t_ns, e) in enumerate(zip(est.t_ns.tolist(), est.estimates, strict=True)):
        pub.publish(rm.estimate_message(e, t_ns))
        if k % 50 == 0:
            ros_graph.spin_until(lambda: False, timeout_s=0.05)
    if spin_after_s:
        ros_graph.spin_until(lambda: False, timeout_s=spin_after_s)
    before_end = len(states)
    status.publish(_status("estimator", {"/adhesion/creep_forces": len(est.estimates)}, True))
    return node, states, events, before_end


def _assert_offline_detections(ros_graph, node, states, events, offline):
    from rail_adhesion.detection.detector import AdhesionEvent as CoreEvent

    expected_states = [d for d in offline.detections if not isinstance(d, CoreEvent)]
    expected_events = [d for d in offline.detections if isinstance(d, CoreEvent)]
    assert len(expected_states) > 5
    assert ros_graph.spin_until(lambda: node.finished and len(states) >= len(expected_states)
                                and len(events) >= len(expected_events), timeout_s=30)
    assert [(s.chainage_m, s.condition) for s in states] == [
        (d.chainage_m, d.condition) for d in expected_states]
    assert [(e.event_id, e.status, e.condition) for e in events] == [
        (d.event_id, d.status, d.condition) for d in expected_events]


def test_detector_node_alone(ros_graph, scenario, offline):
    node, states, events, _ = _detector_fed(ros_graph, scenario, offline)
    _assert_offline_detections(ros_graph, node, states, events, offline)
    assert node.stage.outputs.unplaced == 0  # released at the end, as the fixes would


def test_detector_without_position_readings_is_not_silenced(ros_graph, scenario, offline):
    """No /train/position at all (its topic stopped): the outputs held for the readings of
    their stamps go out once none has come for position_hold_s, before the stream ends, on
    the odometry as it reads (no fix: the offline engine's placement without fixes), counted
    as unplaced."""
    node, states, events, before_end = _detector_fed(
        ros_graph, scenario, offline, {"position_hold_s": 0.2}, spin_after_s=1.0)
    assert before_end > 5
    _assert_offline_detections(ros_graph, node, states, events, offline)
    assert node.stage.outputs.unplaced >= before_end


@pytest.mark.parametrize("kind", ["estimator", "detector", "recorder"])
def test_consumer_announces_itself_only_once_it_is_spun(ros_graph, scenario, tmp_path, kind):
    """A consumer publishes no status while it is built but not spun: producers start on the
    consumers' statuses, and messages that reach a subscription before its executor takes
    them come out a burst per topic (in a process per node, ≈ 100 stamps of one topic ahead of
    the others: past the estimator's reorder window, lost as late). Its first status comes
    from its timer once it spins."""
    from rail_adhesion_msgs.msg import StreamStatus

    from rail_adhesion.ros.nodes.container import NODE_CLASSES
    from rail_adhesion.ros.qos import qos_profile

    overrides = {"scenario": str(scenario.source_path)}
    if kind == "recorder":
        overrides = {"output": str(tmp_path / "bag")}
    node = NODE_CLASSES[kind](ros_graph.context, overrides)
    tester = ros_graph.node(f"{kind}_status_tester")
    seen = []
    sub = tester.create_subscription(StreamStatus, "/pipeline/status", seen.append,
                                     qos_profile("status"))
    assert ros_graph.wait_for_publishers(sub)
    assert not ros_graph.spin_until(lambda: any(m.node == kind for m in seen), timeout_s=0.5)
    ros_graph.add(node)
    assert ros_graph.spin_until(lambda: any(m.node == kind for m in seen), timeout_s=10)


def test_consumer_ends_at_the_finished_status_not_at_a_tick(ros_graph, tmp_path):
    """The end of stream goes down the chain of consumers as the finished statuses arrive:
    with its timers cancelled (no periodic end check), the recorder still closes its bag when
    the producer's finished status comes in — and not at an unfinished one."""
    from rail_adhesion.io.bag import BagReader
    from rail_adhesion.ros.nodes.recorder import RecorderNode
    from rail_adhesion.ros.qos import qos_profile

    node = ros_graph.add(RecorderNode(ros_graph.context, {
        "output": str(tmp_path / "bag"), "topics": ["/wheelset/imu"],
        "producers": ["simulator"]}))
    for timer in list(node.timers):
        timer.cancel()
    tester = ros_graph.node("recorder_end_tester")
    from sensor_msgs.msg import Imu

    imu = tester.create_publisher(Imu, "/wheelset/imu", qos_profile("sensor"))
    status = _status_publisher(tester)
    assert ros_graph.wait_for_subscribers(imu)
    for k in range(10):
        imu.publish(rm.imu_message(1_000_000_000 + k, "wheelset", 0.0, 0.0, 1e-6, 1e-4))
    assert ros_graph.spin_until(lambda: node.bag.message_count == 10)
    status.publish(_status("simulator", {"/wheelset/imu": 10}, finished=False))
    assert not ros_graph.spin_until(lambda: node.done, timeout_s=0.3)
    status.publish(_status("simulator", {"/wheelset/imu": 10}, finished=True))
    assert ros_graph.spin_until(lambda: node.done, timeout_s=10)
    assert BagReader(tmp_path / "bag").message_counts == {"/wheelset/imu": 10}


def test_recorder_node_alone(ros_graph, tmp_path):
    from rail_adhesion.io.bag import BagReader
    from rail_adhesion.ros.nodes.recorder import RecorderNode
    from rail_adhesion.ros.qos import qos_profile

    node = ros_graph.add(RecorderNode(ros_graph.context, {
        "output": str(tmp_path / "bag"), "topics": ["/wheelset/imu", "/train/position"],
        "producers": ["simulator"]}))
    tester = ros_graph.node("recorder_tester")
    from rail_adhesion_msgs.msg import TrackPosition
    from sensor_msgs.msg import Imu

    imu = tester.create_publisher(Imu, "/wheelset/imu", qos_profile("sensor"))
    pos = tester.create_publisher(TrackPosition, "/train/position", qos_profile("sensor"))
    status = _status_publisher(tester)
    assert ros_graph.wait_for_subscribers(imu) and ros_graph.wait_for_subscribers(pos)
    for k in range(30):
        t_ns = 1_000_000_000 + 10_000_000 * k
        imu.publish(rm.imu_message(t_ns, "wheelset", 0.01 * k, 0.0, 1e-6, 1e-4))
        pos.publish(TrackPosition(header=rm.imu_message(t_ns, "map", 0, 0, 0, 0).header,
                                  chainage_m=0.3 * k))
    status.publish(_status("simulator", {"/wheelset/imu": 30, "/train/position": 30}, True))
    assert ros_graph.spin_until(lambda: node.done, timeout_s=30)
    reader = BagReader(tmp_path / "bag")
    assert reader.message_counts == {"/wheelset/imu": 30, "/train/position": 30}
    gyro = [m.angular_velocity.z for _, _, m in reader.messages(["/wheelset/imu"])]
    assert gyro == pytest.approx([0.01 * k for k in range(30)])
    stamps = [t for _, t, _ in reader.raw(["/train/position"])]
    assert stamps == [1_000_000_000 + 10_000_000 * k for k in range(30)]  # log time = stamp


def test_simulator_node_alone(ros_graph, scenario, offline):
    from rail_adhesion_msgs.msg import GroundTruth, SuspensionDeflection, TrackPosition
    from sensor_msgs.msg import Imu

    from rail_adhesion.ros.nodes.simulator import SimulatorNode
    from rail_adhesion.ros.qos import qos_profile

    tester = ros_graph.node("tester")
    status = _status_publisher(tester)
    topics = {"/wheelset/imu": Imu, "/bogie/imu": Imu,
              "/suspension/deflection": SuspensionDeflection,
              "/train/position": TrackPosition, "/sim/ground_truth": GroundTruth}
    got = {t: [] for t in topics}
    newest = {"ns": 0}

    def on(topic):
        def callback(msg):
            got[topic].append(msg)
            newest["ns"] = max(newest["ns"], rm.stamp_ns(msg.header))
        return callback

    for topic, cls in topics.items():
        tester.create_subscription(cls, topic, on(topic), qos_profile("sensor"))
    node = ros_graph.add(SimulatorNode(ros_graph.context, {
        "scenario": str(scenario.source_path), "consumers": ["tester"], "lead_s": 0.2}))
    n = len(offline.simulation.truth)

    def report():
        counts = {t: len(v) for t, v in got.items()}
        status.publish(_status("tester", counts, all(c >= n for c in counts.values()),
                               newest["ns"]))
        return all(c >= n for c in counts.values())

    report()
    timer = tester.create_timer(0.02, report)
    assert ros_graph.spin_until(lambda: node.done, timeout_s=60)
    timer.cancel()
    assert {t: len(v) for t, v in got.items()} == dict.fromkeys(topics, n)
    readings = offline.simulation.readings
    np.testing.assert_array_equal([m.angular_velocity.z for m in got["/wheelset/imu"]],
                                  readings["wheelset_gyro"])
    np.testing.assert_array_equal([m.yaw_rad for m in got["/suspension/deflection"]],
                                  readings["suspension_yaw_deflection"])
    np.testing.assert_array_equal([m.lateral_force_n for m in got["/sim/ground_truth"]],
                                  offline.simulation.truth.lateral_force_n)


@pytest.mark.parametrize("name", ["simulator", "estimator", "detector", "recorder", "replay"])
def test_every_parameter_is_described(ros_graph, tmp_path, name):
    from sensor_msgs.msg import Imu

    from rail_adhesion.io.bag import BagWriter
    from rail_adhesion.ros.nodes.container import NODE_CLASSES

    with BagWriter(tmp_path / "b") as bag:
        bag.write_message("/wheelset/imu", 1, Imu())
    overrides = {"recorder": {"output": str(tmp_path / "rec")},
                 "replay": {"bag": str(tmp_path / "b")}}.get(name, {})
    node = ros_graph.add(NODE_CLASSES[name](ros_graph.context, overrides))
    names = [n for n in node._parameters if n != "use_sim_time"]
    assert len(names) >= 5
    undocumented = [n for n in names if not node.describe_parameter(n).description]
    assert undocumented == []


def test_estimator_and_detector_end_after_lost_messages(ros_graph, scenario, offline):
    """Producers announce more messages than arrive (lost at real-time pace): the estimator
    and the detector end end_idle_s after the stream went quiet — estimating what did arrive —
    instead of waiting forever (the recorder downstream would wait for them, too)."""
    from rail_adhesion_msgs.msg import CreepForceEstimate

    from rail_adhesion.pipeline.engine import sensor_messages
    from rail_adhesion.ros.nodes.detector import DetectorNode
    from rail_adhesion.ros.nodes.estimator import EstimatorNode
    from rail_adhesion.ros.qos import qos_profile

    est = ros_graph.add(EstimatorNode(ros_graph.context, {
        "scenario": str(scenario.source_path), "end_idle_s": 0.5}, name="estimator_loss"))
    det = ros_graph.add(DetectorNode(ros_graph.context, {
        "scenario": str(scenario.source_path), "end_idle_s": 0.5,
        "producers": ["estimator_feed"]}, name="detector_loss"))
    tester = ros_graph.node("loss_tester")
    pubs = sensor_publishers(tester)
    status = _status_publisher(tester)
    for pub in pubs.values():
        assert ros_graph.wait_for_subscribers(pub)
    track = scenario.track
    n = 0
    for group in list(sensor_messages(offline.simulation))[:60]:
        for m in group:
            pubs[m.kind].publish(sensor_ros_message(m, track))
        n += 1
    counts = {t: n + 5 for t in ("/train/position", "/wheelset/imu", "/bogie/imu",
                                 "/suspension/deflection")}   # 5 per topic never arrive
    status.publish(_status("simulator", counts, finished=True))
    assert ros_graph.spin_until(lambda: est.finished, timeout_s=30)
    assert est.received["/train/position"] == n
    # the loss reported: what was announced and did not come, per topic, on /diagnostics
    assert est.stream.missing == dict.fromkeys(counts, 5)
    level, message, values = est.health()
    assert level >= 1 and "20 announced message(s) never arrived" in message
    assert values["missing./suspension/deflection"] == "5"
    # the detector: an upstream that announced estimates it never sent
    feed = tester.create_publisher(CreepForceEstimate, "/adhesion/creep_forces",
                                   qos_profile("stream"))
    assert ros_graph.wait_for_subscribers(feed)
    for k, e in enumerate(offline.estimates.estimates[:40]):
        feed.publish(rm.estimate_message(e, int(offline.estimates.t_ns[k])))
    # (the detector also hears estimator_loss's estimates on the same topic)
    status.publish(_status("estimator_feed", {"/adhesion/creep_forces": 1000}, finished=True))
    assert ros_graph.spin_until(lambda: det.finished, timeout_s=30)
    assert 40 <= det.received["/adhesion/creep_forces"] < 1000


def test_recorder_closes_after_lost_messages(ros_graph, tmp_path):
    """A producer announces more messages than arrive (lost in transport): the recorder
    closes the bag end_idle_s after the stream went quiet instead of waiting forever."""
    from rail_adhesion_msgs.msg import TrackPosition

    from rail_adhesion.io.bag import BagReader
    from rail_adhesion.ros.nodes.recorder import RecorderNode
    from rail_adhesion.ros.qos import qos_profile

    # /diagnostics recorded, as by default: the recorder's own status, once a second, is no
    # arrival of what the producer announced (it kept the bag open for ever)
    node = ros_graph.add(RecorderNode(ros_graph.context, {
        "output": str(tmp_path / "bag"), "topics": ["/train/position", "/diagnostics"],
        "producers": ["simulator"], "end_idle_s": 1.5}))
    tester = ros_graph.node("recorder_loss_tester")
    pos = tester.create_publisher(TrackPosition, "/train/position", qos_profile("sensor"))
    status = _status_publisher(tester)
    assert ros_graph.wait_for_subscribers(pos)
    for k in range(10):
        t_ns = 1_000_000_000 + 10_000_000 * k
        pos.publish(TrackPosition(header=rm.imu_message(t_ns, "map", 0, 0, 0, 0).header,
                                  chainage_m=0.3 * k))
    status.publish(_status("simulator", {"/train/position": 12}, True))  # 2 never arrive
    announced = time.monotonic()
    assert ros_graph.spin_until(lambda: node.done, timeout_s=30)
    assert time.monotonic() - announced < 1.5 + 5.0  # the grace time, and the checks' slack
    reader = BagReader(tmp_path / "bag")
    assert reader.message_counts["/train/position"] == 10
    # the loss is in the bag: the recorder's last status, WARN, names the topic and the count
    last = [m.status[0] for _, _, m in reader.messages(["/diagnostics"])
            if m.status[0].name == "rail_adhesion/recorder"][-1]
    values = {kv.key: kv.value for kv in last.values}
    assert last.level == b"\x01" and "/train/position 2" in last.message
    assert values["missing./train/position"] == "2" and values["missing_messages"] == "2"


@pytest.mark.parametrize("node_name", ["estimator", "detector"])
@pytest.mark.parametrize(("overrides", "message"), [
    ({"track_source": "survey"}, "parameter track_source: one of database, matched, on_board"),
    ({"track_source": "on_board"}, "parameter track_bag: required with track_source on_board"),
    ({"track_source": "on_board", "track_bag": "b", "track_start_offset_s": -1.0},
     "parameter track_start_offset_s: must be >= 0"),
])
def test_track_parameters_are_validated(ros_graph, scenario, node_name, overrides, message):
    """A bad track parameter of the estimator or detector node: a ValueError naming it."""
    from rail_adhesion.ros.nodes.container import NODE_CLASSES

    with pytest.raises(ValueError, match=message):
        NODE_CLASSES[node_name](ros_graph.context, {"scenario": str(scenario.source_path),
                                                    **overrides}, name=f"{node_name}_bad")
