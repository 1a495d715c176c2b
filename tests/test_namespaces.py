"""Two pipelines in two namespaces on one graph (`-r __ns:=...`), each estimating its own
wheelset: a left-hand and a right-hand curve of different lengths, run at the same time."""

from __future__ import annotations

import textwrap

import numpy as np
import pytest

pytestmark = pytest.mark.ros


def scenario(direction: str, curve_m: float) -> str:
    return textwrap.dedent(f"""\
        name: ns_{direction}
        seed: 11
        speed_mps: 25.0
        track:
          sections:
            - {{kind: straight, length_m: 20}}
            - {{kind: transition, length_m: 20}}
            - {{kind: curve, length_m: {curve_m}, radius_m: 500, cant_mm: 60,
                direction: {direction}}}
          irregularity: {{kind: none}}
        adhesion: {{default: dry}}
        sensors: {{rate_hz: 100, noise_scale: 1.0}}
        """)


def read_bag(path):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    with AnyReader([path], default_typestore=get_typestore(Stores.ROS2_KILTED)) as reader:
        out = {}
        for c in reader.connections:
            out[c.topic] = [reader.deserialize(raw, c.msgtype)
                            for _, _, raw in reader.messages([c])]
    return out


def test_two_namespaced_pipelines_each_estimate_their_own_wheelset(ros_graph, node_process,
                                                                  tmp_path):
    cases = {"/car1/ws1": ("left", 60.0), "/car2/ws2": ("right", 90.0)}
    procs = {}
    for ns, (direction, curve_m) in cases.items():
        path = tmp_path / f"{direction}.yaml"
        path.write_text(scenario(direction, curve_m))
        procs[ns] = node_process(
            "container", "--ros-args", "-r", f"__ns:={ns}",
            "-p", "nodes:=[simulator,estimator,detector,recorder]",
            # at real-time pace (4–5 s) the pipelines last long enough to be seen in the graph
            "-p", "pace:=realtime",
            "-p", f"scenario:={path}", "-p", f"output:={tmp_path / direction}")
    observer = ros_graph.node("ns_observer")
    # the graph holds each pipeline's topics under its namespace, none in the root
    assert ros_graph.spin_until(lambda: all(
        f"{ns}/adhesion/creep_forces" in dict(observer.get_topic_names_and_types())
        for ns in cases), timeout_s=60)
    assert "/adhesion/creep_forces" not in dict(observer.get_topic_names_and_types())
    for ns, proc in procs.items():
        proc.process.wait(timeout=240)
        code, output = proc.stop()
        assert code == 0, f"{ns}: exit {code}\n{output[-3000:]}"
    means = {}
    for direction, curve_m in cases.values():
        bag = read_bag(tmp_path / direction)  # today's names in the bag
        n = 1 + round((40.0 + curve_m) / 25.0 * 100)
        assert len(bag["/train/position"]) == len(bag["/adhesion/creep_forces"]) == n
        truth = np.array([m.lateral_force_n for m in bag["/sim/ground_truth"]])
        x = np.array([m.chainage_m for m in bag["/sim/ground_truth"]])
        estimate = np.array([m.lateral_force_n for m in bag["/adhesion/creep_forces"]])
        body = x > 40.0 + 20.0  # the curve body, past the transition's settling
        means[direction] = truth[body].mean(), estimate[body].mean()
        assert abs(means[direction][1] - means[direction][0]) < 0.5 * abs(means[direction][0])
    # the two wheelsets curve opposite ways: each estimate follows its own, not the other's
    assert means["left"][0] * means["right"][0] < 0
    assert means["left"][1] * means["right"][1] < 0
