"""Replay node: publishes a recorded bag's topics with their original timing, scaled by
``rate``, or as fast as the consumers allow (rate 0). The serialised messages are published
as recorded (no deserialisation); /clock follows the recorded time.
"""

from __future__ import annotations

import sys
import time

from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from rail_adhesion.io import messages as rm
from rail_adhesion.io import topics
from rail_adhesion.io.bag import BagReader, message_class
from rail_adhesion.ros.diagnostics import Diagnostics
from rail_adhesion.ros.names import relative
from rail_adhesion.ros.params import declare_from_file, parameter_overrides
from rail_adhesion.ros.qos import qos_profile
from rail_adhesion.ros.spin import spin_node
from rail_adhesion.ros.stream import ProducerStream

NODE_NAME = "replay"


class ReplayNode(Node):
    """A bag's topics, published as recorded (parameters: config/replay.yaml)."""

    def __init__(self, context=None, overrides: dict | None = None, name: str = NODE_NAME):
        super().__init__(name, context=context,
                         parameter_overrides=parameter_overrides(overrides))
        self.p = p = self._declare_parameters()
        self.reader = BagReader(p["bag"])
        wanted = [t for t in p["topics"] if t in self.reader.topics]
        if not wanted:
            raise ValueError(f"parameter topics: none of {p['topics']} is in {p['bag']}")
        self.pub = {}
        for topic_name in wanted:
            type_name = self.reader.topics[topic_name]
            known = topics.BY_NAME.get(topic_name)
            qos = qos_profile(known.qos if known else "sensor")
            self.pub[topic_name] = self.create_publisher(message_class(type_name),
                                                         relative(topic_name), qos)
        self.clock = self.create_publisher(Clock, topics.CLOCK.name, qos_profile("clock"))
        self.messages = self.reader.raw(wanted)
        self.pending = next(self.messages, None)
        self.first_ns = None if self.pending is None else self.pending[1]
        self.skip_until = (None if self.first_ns is None
                           else self.first_ns + int(p["start_offset_s"] * 1e9))
        self.stream = ProducerStream(self, self.pub, p["consumers"],
                                     start_timeout_s=p["start_timeout_s"], linger_s=p["linger_s"])
        self.reporter, self.monitor = self.stream.reporter, self.stream.monitor
        self.consumers = self.stream.consumers
        self.diagnostics = Diagnostics(self, name)
        self.lead_ns = int(p["lead_s"] * 1e9)
        self.clock_ns = int(p["clock_period_s"] * 1e9)
        self.next_clock = 0
        self.running = False
        self.done = False
        self.published = 0
        self.create_timer(0.001 if p["rate"] == 0 else 0.005, self._tick)

    def _declare_parameters(self) -> dict:
        """The parameters of config/replay.yaml, validated."""
        p = declare_from_file(self, "replay.yaml", NODE_NAME)
        if not p["bag"]:
            raise ValueError("parameter bag: the bag to replay is required")
        if p["rate"] < 0 or p["start_offset_s"] < 0 or p["lead_s"] <= 0:
            raise ValueError("parameters rate, start_offset_s must be >= 0 and lead_s > 0")
        return p

    def _tick(self) -> None:
        if self.done:
            return
        if not self.running:
            phase = self.stream.start()
            if phase == ProducerStream.RUNNING:
                self.running = True
            elif phase == ProducerStream.GAVE_UP:
                self.get_logger().error("consumers did not appear; giving up")
                self.done = True
            return
        if self.pending is None:
            self._linger()
            return
        budget = self.p["batch"]
        while self.pending is not None and budget > 0:
            topic_name, t_ns, data = self.pending
            if t_ns < self.skip_until:
                self.pending = next(self.messages, None)
                continue
            if self.p["rate"] > 0:
                due = (time.monotonic() - self.stream.started) * self.p["rate"]
                if (t_ns - self.skip_until) * 1e-9 > due:
                    break
            elif self.monitor.behind(self.consumers, t_ns, self.lead_ns):
                break
            self.pub[topic_name].publish(data)
            self.reporter.count(topic_name, t_ns)
            if self.clock_ns and t_ns >= self.next_clock:
                self.clock.publish(Clock(clock=rm.stamp(t_ns)))
                self.next_clock = t_ns + self.clock_ns
            self.published += 1
            self.diagnostics.tick()
            budget -= 1
            self.pending = next(self.messages, None)
        self.reporter.progress()
        self.diagnostics.maybe_publish(self.reporter.stamp_ns, 0, "replaying", {
            "messages_published": self.published})

    def _linger(self) -> None:
        first = self.stream.finished_at is None
        outcome = self.stream.end()  # the first call announces the end
        if first:
            self.get_logger().info(f"replayed {self.published} messages")
        self.done = outcome is not None


def main(args=None) -> int:
    return spin_node(ReplayNode, args)


if __name__ == "__main__":
    sys.exit(main())
