"""Launch-free test harness on a real ROS 2 graph.

Every test that touches ROS gets its own rclpy Context and executor; helpers wait for graph
conditions (matched publishers/subscriptions, node names) by spinning, never by bare sleeps.
DDS stays on loopback and the run uses a domain of its own.
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

# Before anything can start rclpy: discovery on loopback only, and a domain of this run's own.
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.setdefault("ROS_DOMAIN_ID", str(os.getpid() % 90 + 10))
os.environ.setdefault("MPLBACKEND", "Agg")
# as rail_adhesion/__init__.py, before a test module loads numpy: the same numbers as the CLI
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("ROS_HOME", str(Path(__file__).resolve().parents[1] / ".ros"))

try:
    from hypothesis import settings

    settings.register_profile("ci", derandomize=True, deadline=None, print_blob=True)
    settings.register_profile("dev", deadline=None)
    settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
except ImportError:  # pragma: no cover - hypothesis is in requirements/tools.txt
    pass

REPO_ROOT = Path(__file__).resolve().parents[1]
INSTALL_LIB = REPO_ROOT / "install" / "rail_adhesion" / "lib" / "rail_adhesion"
NODE_EXECUTABLES = ("simulator", "estimator", "detector", "recorder", "replay", "container")


def spin_until(executor, predicate: Callable[[], bool], timeout_s: float = 15.0) -> bool:
    """Spin ``executor`` until ``predicate()`` is true or the timeout passes."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return True
        executor.spin_once(timeout_sec=0.05)
    return predicate()


class RosGraph:
    """An isolated rclpy context with one executor and the nodes created on it."""

    def __init__(self) -> None:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor

        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.nodes: list = []

    def node(self, name: str, **kwargs):
        from rclpy.node import Node

        node = Node(name, context=self.context, **kwargs)
        self.executor.add_node(node)
        self.nodes.append(node)
        return node

    def add(self, node):
        self.executor.add_node(node)
        self.nodes.append(node)
        return node

    def spin_until(self, predicate: Callable[[], bool], timeout_s: float = 15.0) -> bool:
        return spin_until(self.executor, predicate, timeout_s)

    def wait_for_subscribers(self, publisher, count: int = 1, timeout_s: float = 15.0) -> bool:
        return self.spin_until(lambda: publisher.get_subscription_count() >= count, timeout_s)

    def wait_for_publishers(self, subscription, count: int = 1, timeout_s: float = 15.0) -> bool:
        return self.spin_until(lambda: subscription.get_publisher_count() >= count, timeout_s)

    def wait_for_node(self, observer, name: str, timeout_s: float = 20.0) -> bool:
        return self.spin_until(lambda: name in observer.get_node_names(), timeout_s)

    def close(self) -> None:
        import rclpy

        for node in reversed(self.nodes):
            self.executor.remove_node(node)
            node.destroy_node()
        self.executor.shutdown()
        if self.context.ok():
            rclpy.shutdown(context=self.context)


@pytest.fixture
def ros_graph() -> Iterator[RosGraph]:
    graph = RosGraph()
    try:
        yield graph
    finally:
        graph.close()


class NodeProcess:
    """A node executable run as a subprocess of the test, stopped with SIGINT at the end."""

    def __init__(self, executable: Path, args: list[str]) -> None:
        self.executable = executable
        self.process = subprocess.Popen(
            [str(executable), *args],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            env=os.environ.copy(),
        )

    def stop(self, timeout_s: float = 15.0) -> tuple[int, str]:
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
        try:
            output, _ = self.process.communicate(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            self.process.kill()
            output, _ = self.process.communicate()
        return self.process.returncode, output


@pytest.fixture
def node_process() -> Iterator[Callable[..., NodeProcess]]:
    started: list[NodeProcess] = []

    def start(name: str, *args: str) -> NodeProcess:
        proc = NodeProcess(INSTALL_LIB / name, list(args))
        started.append(proc)
        return proc

    try:
        yield start
    finally:
        for proc in started:
            proc.stop()


# -- sensor streams on the graph ---------------------------------------------------------------

def sensor_publishers(node) -> dict:
    """One publisher per sensor topic kind (rail_adhesion.pipeline.stages kinds), sensor QoS."""
    from rail_adhesion_msgs.msg import SuspensionDeflection, TrackPosition
    from sensor_msgs.msg import Imu

    from rail_adhesion.pipeline.stages import BOGIE_IMU, DEFLECTION, POSITION, WHEELSET_IMU
    from rail_adhesion.ros.qos import qos_profile

    qos = qos_profile("sensor")
    return {POSITION: node.create_publisher(TrackPosition, "/train/position", qos),
            WHEELSET_IMU: node.create_publisher(Imu, "/wheelset/imu", qos),
            BOGIE_IMU: node.create_publisher(Imu, "/bogie/imu", qos),
            DEFLECTION: node.create_publisher(SuspensionDeflection, "/suspension/deflection",
                                              qos)}


def sensor_ros_message(m, track):
    """The ROS message of a pipeline SensorMessage (zero variances, frame "x" for the IMUs)."""
    from rail_adhesion.io import messages as rm
    from rail_adhesion.pipeline.stages import DEFLECTION, POSITION

    if m.kind == POSITION:
        return rm.position_message(m.t_ns, m.a, m.b, track)
    if m.kind == DEFLECTION:
        return rm.deflection_message(m.t_ns, m.a, m.b, 0.0, 0.0)
    return rm.imu_message(m.t_ns, "x", m.a, m.b, 0.0, 0.0)
