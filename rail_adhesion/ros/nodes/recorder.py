"""Recorder node: writes the pipeline's topics to an MCAP rosbag2 directory.

Subscriptions are raw (the serialised CDR is written as received, nothing is deserialised);
the log time of a message is its header stamp, i.e. sensor/simulation time, so bags from the
ROS and the offline engines line up sample for sample. The bag is finished (summary and
metadata.yaml) when every producer has finished and all its messages have arrived, and on
SIGINT/SIGTERM.

A SIGKILL cannot be caught: to bound what it loses, the chunk in progress is finished and
handed to the OS every ``flush_period_s`` of log time and of wall time (whichever comes
first), so a killed recording loses at most that much; ``rail-adhesion reindex`` makes the
rest a complete bag again.
"""

from __future__ import annotations

import math
import struct
import sys

from rclpy.node import Node
from rclpy.serialization import serialize_message

from rail_adhesion.io import topics
from rail_adhesion.io.bag import BagWriter, message_class, write_run_info
from rail_adhesion.ros.diagnostics import Diagnostics
from rail_adhesion.ros.names import relative
from rail_adhesion.ros.params import (
    END_IDLE_PARAMETER,
    NICENESS_PARAMETER,
    declare_from_file,
    end_idle_s,
    parameter_overrides,
)
from rail_adhesion.ros.qos import qos_profile
from rail_adhesion.ros.spin import spin_node
from rail_adhesion.ros.stream import ConsumerStream
from rail_adhesion.scenario.loader import load_scenario

NODE_NAME = "recorder"
NODE_PARAMETERS = {
    "flush_period_s": (1.0, "[s] finish the MCAP chunk in progress at least this often (log "
                            "time and wall time): the most a SIGKILL can lose; 0 = only by "
                            "chunk_size"),
    "end_idle_s": END_IDLE_PARAMETER,
    "niceness": NICENESS_PARAMETER,
}
_STAMP = struct.Struct("<iI")  # builtin_interfaces/Time right after the 4-byte CDR header


def header_stamp_ns(data: bytes) -> int:
    """Stamp of a CDR message whose first field is a Header (or a Time, as in Clock)."""
    sec, nanosec = _STAMP.unpack_from(data, 4)
    return sec * 1_000_000_000 + nanosec


class RecorderNode(Node):
    """The pipeline's topics into an MCAP bag (parameters: config/recorder.yaml and
    :data:`NODE_PARAMETERS`)."""

    def __init__(self, context=None, overrides: dict | None = None, name: str = NODE_NAME):
        super().__init__(name, context=context,
                         parameter_overrides=parameter_overrides(overrides))
        p = self._declare_parameters()
        self.end_idle_s = p["end_idle_s"]
        self.bag = self._open_bag(p)
        if p["scenario"]:
            scenario = load_scenario(p["scenario"])
            write_run_info(self.bag, scenario)
            if scenario.varying_speed:  # the simulator adds the longitudinal sensors
                p["topics"] = [*p["topics"], *(t.name for t in topics.LONGITUDINAL_TOPICS
                                               if t.name not in p["topics"])]
        self.done = False
        self._seen = 0  # messages written at the last check
        # messages received per topic: the reporter's counts (published in the status)
        self.stream = ConsumerStream(
            self, p["topics"], every=250, producers=p["producers"], received=None,
            end_idle_s=self.end_idle_s, on_end=self._end_of_stream, on_check=self._on_check)
        self.reporter, self.monitor = self.stream.reporter, self.stream.monitor
        self.received = self.reporter.counts
        for topic_name in p["topics"]:
            topic = topics.BY_NAME[topic_name]
            self.bag.add_topic(topic)
            self.create_subscription(message_class(topic.type_name), relative(topic_name),
                                     self._callback(topic_name), qos_profile(topic.qos),
                                     raw=True)
        self.diagnostics = Diagnostics(self, name)
        if p["flush_period_s"]:
            self.create_timer(p["flush_period_s"], self._flush)
        self._written_at_flush = 0

    def _declare_parameters(self) -> dict:
        """The parameters of config/recorder.yaml and :data:`NODE_PARAMETERS`, validated."""
        p = declare_from_file(self, "recorder.yaml", NODE_NAME, NODE_PARAMETERS)
        flush_s = p["flush_period_s"]
        if not (math.isfinite(flush_s) and flush_s >= 0):
            raise ValueError(f"parameter flush_period_s: must be >= 0 (got {flush_s})")
        p["end_idle_s"] = end_idle_s(p["end_idle_s"])
        if not p["chunk_size"] > 0:
            raise ValueError(f"parameter chunk_size: must be > 0 (got {p['chunk_size']})")
        if not p["output"]:
            raise ValueError("parameter output: the bag directory is required")
        if p["compression"] not in ("zstd", "lz4", "none"):
            raise ValueError(f"parameter compression: zstd, lz4 or none (got "
                             f"{p['compression']!r})")
        unknown = [t for t in p["topics"] if t not in topics.BY_NAME]
        if unknown:
            raise ValueError(f"parameter topics: unknown topic(s) {unknown}")
        return p

    @staticmethod
    def _open_bag(p: dict) -> BagWriter:
        try:
            # zstd / none: chunks laid out in bulk (mcap_bulk), full ones compressed and
            # written off the executor's thread; lz4: the mcap library's
            return BagWriter(p["output"], chunk_size=int(p["chunk_size"]),
                             compression=p["compression"],
                             flush_period_s=p["flush_period_s"] or None,
                             bulk=p["compression"] in ("zstd", "none"),
                             background=p["compression"] in ("zstd", "none"))
        except OSError as exc:
            raise ValueError(f"parameter output: cannot create {p['output']!r} "
                             f"({exc.strerror})") from None

    def _callback(self, topic_name):
        write, reporter = self.bag.write, self.reporter

        def on_message(data: bytes) -> None:
            # the least per message: the arrival time and the rate are taken in the timer
            t_ns = header_stamp_ns(data)
            write(topic_name, t_ns, data)
            reporter.count(topic_name, t_ns)
            reporter.progress()

        return on_message

    def _flush(self) -> None:
        """Wall-clock bound: a stalled stream's last messages reach the disk too."""
        count = self.bag.message_count
        if not self.bag.closed and count != self._written_at_flush:
            self.bag.flush()
            self._written_at_flush = count

    def _on_check(self) -> None:
        """At each end-of-stream check: the arrivals since the last one (their rate for
        /diagnostics; nothing is taken per message)."""
        written = self.bag.message_count
        if written != self._seen:
            self.diagnostics.tick(n=written - self._seen)
            self._seen = written
        if not self.done:
            self.diagnostics.maybe_publish(self.reporter.stamp_ns, 0, "recording", {
                "messages_written": self.bag.message_count, "bag": str(self.bag.directory)})

    def _end_of_stream(self, missing: dict) -> None:
        level, loss, values = self.stream.loss()
        if loss:  # the last status, into the bag itself (a published one comes too late)
            status = self.diagnostics.publish(self.reporter.stamp_ns, level, loss, {
                "messages_written": self.bag.message_count, **values})
            if topics.DIAGNOSTICS.name in self.received:
                self.bag.write(topics.DIAGNOSTICS.name, self.reporter.stamp_ns,
                               serialize_message(status))
        self.close()
        if loss:
            self.get_logger().warning(
                f"bag closed incomplete: {loss} (messages waited for {self.end_idle_s:g} s "
                f"after the producers' end); {self.bag.message_count} messages in "
                f"{self.bag.directory}")
        else:
            self.get_logger().info(
                f"bag complete: {self.bag.message_count} messages in {self.bag.directory}")

    def close(self) -> None:
        if not self.bag.closed:
            self.bag.close()
            self.stream.finish()
        self.done = True


def main(args=None) -> int:
    return spin_node(RecorderNode, args)


if __name__ == "__main__":
    sys.exit(main())
