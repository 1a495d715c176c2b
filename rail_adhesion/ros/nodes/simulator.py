"""Simulator node: integrates the scenario and publishes the sensors, position and truth.

A thin adapter: :func:`rail_adhesion.sim.longitudinal.simulator_for` and
:class:`rail_adhesion.sim.sensors.SensorSuite` compute a block of samples at a time, which
:func:`rail_adhesion.pipeline.recording.simulation_rows` (the offline recorder's encoding) turns
into
messages; this node publishes them one sample at a time. In ``max`` pace it runs ahead of its
slowest consumer by at most ``lead_s`` of sensor time (their progress arrives on
/pipeline/status), so no sample is ever dropped from a queue.
"""

from __future__ import annotations

import math
import sys
import time

from rail_adhesion_msgs.msg import (
    AxleLoad,
    AxleSpeed,
    GroundTruth,
    ReferenceSpeed,
    SuspensionDeflection,
    TrackPosition,
    TractionDemand,
)
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, NavSatFix

from rail_adhesion.io import messages as rm
from rail_adhesion.io import topics
from rail_adhesion.io.cdr import split_blobs
from rail_adhesion.pipeline.engine import SimulationRun, sample_stamps_ns
from rail_adhesion.pipeline.recording import axle_load_blob, simulation_rows
from rail_adhesion.ros.diagnostics import Diagnostics
from rail_adhesion.ros.names import relative
from rail_adhesion.ros.params import declare_from_file, parameter_overrides
from rail_adhesion.ros.qos import qos_profile
from rail_adhesion.ros.spin import spin_node
from rail_adhesion.ros.stream import ProducerStream
from rail_adhesion.scenario.loader import load_scenario
from rail_adhesion.sim.longitudinal import simulator_for
from rail_adhesion.sim.sensors import SensorSuite, load_weigh

NODE_NAME = "simulator"
#: samples integrated and encoded at a time: at max pace a block long enough to amortise the
#: vectorised work; at real-time pace a short one, so the sensors still go out evenly — a block
#: costs ≈ 0.9 ms of fixed overhead up to ≈ 64 samples (16: 57 µs a sample, 64: 14 µs), so 64
BLOCK_MAX = 1024
BLOCK_REALTIME = 64
#: the sensor topics and their message types (the order of the status's counts)
SENSOR_TYPES = {topics.WHEELSET_IMU.name: Imu, topics.BOGIE_IMU.name: Imu,
                topics.SUSPENSION.name: SuspensionDeflection, topics.POSITION.name: TrackPosition}
#: the longitudinal sensor topics, published with a speed profile (physics.md §4.6)
LONGITUDINAL_TYPES = {topics.AXLE_SPEED.name: AxleSpeed,
                      topics.REFERENCE_SPEED.name: ReferenceSpeed,
                      topics.TRACTION_DEMAND.name: TractionDemand}
#: published per sample in this order (the truth last, when it is published)
ORDER = (topics.POSITION.name, topics.FIX.name, topics.WHEELSET_IMU.name,
         topics.BOGIE_IMU.name, topics.SUSPENSION.name, *LONGITUDINAL_TYPES,
         topics.GROUND_TRUTH.name)

class SimulatorNode(Node):
    """The scenario's truth and sensors, published sample by sample (parameters:
    config/simulator.yaml)."""

    def __init__(self, context=None, overrides: dict | None = None, name: str = NODE_NAME):
        super().__init__(name, context=context,
                         parameter_overrides=parameter_overrides(overrides))
        self.p = p = self._declare_parameters()
        self.scenario = load_scenario(p["scenario"] or None)
        self.sim = simulator_for(self.scenario)
        self.sensors = SensorSuite.from_scenario(self.scenario)
        self.var = {n: s.white_std**2 for n, s in self.sensors.specs.items()}
        self.var.update({n: s.white_std**2 for n, s in self.sensors.longitudinal_specs.items()})
        sensor_qos = qos_profile("sensor")
        types = {**SENSOR_TYPES, **(LONGITUDINAL_TYPES if self.scenario.varying_speed else {})}
        self.pub = {topic: self.create_publisher(cls, relative(topic), sensor_qos)
                    for topic, cls in types.items()}
        self.pub[topics.FIX.name] = self.create_publisher(NavSatFix, relative(topics.FIX.name),
                                                          sensor_qos)
        # the load-weigh signal: before the sensors of its stamp, a reading a second
        self.pub[topics.AXLE_LOAD.name] = self.create_publisher(
            AxleLoad, relative(topics.AXLE_LOAD.name), sensor_qos)
        self.load_weigh = load_weigh(self.scenario)
        if p["publish_truth"]:
            self.pub[topics.GROUND_TRUTH.name] = self.create_publisher(
                GroundTruth, relative(topics.GROUND_TRUTH.name), sensor_qos)
        # samples are integrated, read and encoded a block at a time — the offline
        # recorder's arrays and rows (recording.simulation_rows), so both engines send the
        # same bytes — and published one sample at a time
        self.block = BLOCK_MAX if p["pace"] == "max" else BLOCK_REALTIME
        self._order = [topic for topic in ORDER if topic in self.pub]
        self._publish = [self.pub[topic].publish for topic in self._order]
        self._pending: list = []  # (t_ns, blobs in _order) of the block not yet published
        self._next = 0
        self.clock = self.create_publisher(Clock, topics.CLOCK.name, qos_profile("clock"))
        self.clock_every = (max(1, round(p["clock_period_s"] * self.sim.rate_hz))
                            if p["clock_period_s"] > 0 else 0)
        self.stream = ProducerStream(self, self.pub, p["consumers"],
                                     start_timeout_s=p["start_timeout_s"], linger_s=p["linger_s"])
        self.reporter, self.monitor = self.stream.reporter, self.stream.monitor
        self.consumers = self.stream.consumers
        self.diagnostics = Diagnostics(self, name)
        self.published = 0
        self.running = False
        self.done = False
        self.lead_ns = int(p["lead_s"] * 1e9)
        # realtime: one tick per sample (at most 1 kHz), so that the sensors arrive as a
        # real sensor's do, evenly, not a few samples at a time
        period = 0.001 if p["pace"] == "max" else max(1.0 / self.sim.rate_hz, 0.001)
        self.timer = self.create_timer(period, self._tick)

    def _declare_parameters(self) -> dict:
        """The parameters of config/simulator.yaml, validated."""
        p = declare_from_file(self, "simulator.yaml", NODE_NAME)
        if p["pace"] not in ("max", "realtime"):
            raise ValueError(f"parameter pace: must be max or realtime (got {p['pace']!r})")
        for key in ("real_time_factor", "lead_s", "start_timeout_s", "linger_s"):
            if not p[key] > 0:
                raise ValueError(f"parameter {key}: must be > 0 (got {p[key]})")
        if p["batch"] < 1:
            raise ValueError(f"parameter batch: must be >= 1 (got {p['batch']})")
        return p

    def _tick(self) -> None:
        if self.done:
            return
        if not self.running:
            # the first block (and the compiled loop) before the clock starts; here, not in
            # __init__, so that a SIGTERM meanwhile still ends the node cleanly
            if not self._pending:
                self._fill()
            phase = self.stream.start()
            if phase == ProducerStream.RUNNING:
                self.running = True
                self.get_logger().info(
                    f"scenario {self.scenario.name}: {self.sim.n_samples} samples at "
                    f"{self.sim.rate_hz:g} Hz, pace {self.p['pace']}")
            elif phase == ProducerStream.GAVE_UP:
                self.get_logger().error(
                    f"consumers {self.consumers} did not appear within "
                    f"{self.p['start_timeout_s']} s; giving up")
                self.done = True
            return
        if self.published >= self.sim.n_samples:
            self._linger()
            return
        # Both paces keep within lead_s of the slowest consumer (nothing is ever dropped
        # from a queue); realtime additionally waits for the scaled wall clock.
        sim_time = math.inf
        if self.p["pace"] == "realtime":
            sim_time = (time.monotonic() - self.stream.started) * self.p["real_time_factor"]
        # the consumers' progress does not change within the tick (no callback runs)
        horizon_ns = self.monitor.horizon(self.consumers, self.lead_ns)
        for _ in range(self.p["batch"]):
            if (self.published >= self.sim.n_samples or self._next_time() > sim_time
                    or rm.seconds_to_ns(self._next_time()) > horizon_ns):
                break
            self._publish_one()
        self.reporter.progress()
        self.diagnostics.maybe_publish(self.reporter.stamp_ns, 0, "running", {
            "samples_published": self.published, "samples_total": self.sim.n_samples})

    def _next_time(self) -> float:
        return self.published / self.sim.rate_hz

    def _fill(self) -> None:
        """The next block: integrate, read the sensors, encode every topic's messages."""
        truth = self.sim.take(self.block)
        readings = self.sensors.measure(truth)
        if self.scenario.varying_speed:
            readings.update(self.sensors.measure_longitudinal(truth))
        run = SimulationRun(self.scenario, truth, readings, self.var)
        t_ns = sample_stamps_ns(run)
        rows = simulation_rows(run, t_ns, with_truth=topics.GROUND_TRUTH.name in self.pub)
        blobs = [split_blobs(rows[name]) for name in self._order]
        self._pending = list(zip(t_ns, zip(*blobs, strict=True), strict=True))
        self._next = 0

    def _publish_one(self) -> None:
        if self._next >= len(self._pending):
            self._fill()
        t_ns, blobs = self._pending[self._next]
        self._next += 1
        if self.published % self.load_weigh.every == 0:
            self.pub[topics.AXLE_LOAD.name].publish(axle_load_blob(self.load_weigh, t_ns))
            self.reporter.count(topics.AXLE_LOAD.name, t_ns)
        for publish, data in zip(self._publish, blobs, strict=True):
            publish(data)
        self.reporter.count_each(self._order, t_ns)
        if self.clock_every and self.published % self.clock_every == 0:
            self.clock.publish(Clock(clock=rm.stamp(t_ns)))
        self.published += 1
        self.diagnostics.tick()

    def _linger(self) -> None:
        first = self.stream.finished_at is None
        outcome = self.stream.end()  # the first call announces the end
        if first:
            elapsed = time.monotonic() - self.stream.started
            self.get_logger().info(
                f"published {self.published} samples in {elapsed:.1f} s "
                f"({self.sim.n_samples / self.sim.rate_hz / max(elapsed, 1e-9):.1f}x real "
                "time)")
            level, loss, values = self.stream.loss()  # consumers given up as lost
            self.diagnostics.publish(self.reporter.stamp_ns, level, loss or "finished",
                                     {"samples_published": self.published, **values})
        if outcome is False:
            self.get_logger().warning("consumers did not finish; stopping anyway")
        self.done = outcome is not None


def main(args=None) -> int:
    return spin_node(SimulatorNode, args)


if __name__ == "__main__":
    sys.exit(main())
