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
import time

from rail_adhesion.ros.nodes._common import (
    END_IDLE_PARAMETER,
    NICENESS_PARAMETER,
    Diagnostics,
    StreamMonitor,
    StreamReporter,
    declare_from_file,
    end_idle_s,
    qos_profile,
    spin_node,
)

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


def make_node(context, overrides: dict | None = None, name: str = NODE_NAME):
    from rclpy.node import Node
    from rclpy.parameter import Parameter

    from rail_adhesion.io import topics
    from rail_adhesion.io.bag import BagWriter, message_class

    class RecorderNode(Node):
        def __init__(self):
            params = [Parameter(k, value=v) for k, v in (overrides or {}).items()]
            super().__init__(name, context=context, parameter_overrides=params)
            p = declare_from_file(self, "recorder.yaml", NODE_NAME, NODE_PARAMETERS)
            flush_s = p["flush_period_s"]
            if not (math.isfinite(flush_s) and flush_s >= 0):
                raise ValueError(f"parameter flush_period_s: must be >= 0 (got {flush_s})")
            self.end_idle_s = end_idle_s(p["end_idle_s"])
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
            try:
                # zstd / none: chunks laid out in bulk (mcap_bulk), full ones compressed and
                # written off the executor's thread; lz4: the mcap library's
                self.bag = BagWriter(p["output"], chunk_size=int(p["chunk_size"]),
                                     compression=p["compression"],
                                     flush_period_s=flush_s or None,
                                     bulk=p["compression"] in ("zstd", "none"),
                                     background=p["compression"] in ("zstd", "none"))
            except OSError as exc:
                raise ValueError(f"parameter output: cannot create {p['output']!r} "
                                 f"({exc.strerror})") from None
            if p["scenario"]:
                from rail_adhesion.io.bag import write_run_info
                from rail_adhesion.scenario.loader import load_scenario

                write_run_info(self.bag, load_scenario(p["scenario"]))
            self.producers = [x for x in p["producers"] if x]
            # messages received per topic: the reporter's counts (published in the status)
            self.reporter = StreamReporter(self, name, p["topics"], every=250)
            self.received = self.reporter.counts
            for topic_name in p["topics"]:
                topic = topics.BY_NAME[topic_name]
                self.bag.add_topic(topic)
                self.create_subscription(message_class(topic.type_name), topic_name,
                                         self._callback(topic_name), qos_profile(topic.qos),
                                         raw=True)
            self.monitor = StreamMonitor(self, name, on_finished=self._check_end)
            self.diagnostics = Diagnostics(self, name)
            self.done = False
            self._last_arrival = time.monotonic()
            self._seen = 0  # messages written at the last timer tick
            self.create_timer(0.05, self._check_end)
            if flush_s:
                self.create_timer(flush_s, self._flush)
            self._written_at_flush = 0
            # no status here: the timer's first heartbeat announces the node once it spins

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

        def _check_end(self) -> None:
            written = self.bag.message_count
            if written != self._seen:  # arrivals since the last tick: their time and rate
                self.diagnostics.tick(n=written - self._seen)
                self._seen = written
                self._last_arrival = time.monotonic()
            self.reporter.heartbeat()
            if not self.done:
                self.diagnostics.maybe_publish(self.reporter.stamp_ns, 0, "recording", {
                    "messages written": self.bag.message_count,
                    "bag": str(self.bag.directory)})
            if self.done or not self.producers:
                return
            missing = self.monitor.ended(self.producers, self.received, self.end_idle_s,
                                         self._last_arrival)
            if missing == {}:
                self.close()
                self.get_logger().info(
                    f"bag complete: {self.bag.message_count} messages in {self.bag.directory}")
            elif missing:
                self.close()
                self.get_logger().warning(
                    f"bag closed with messages missing (announced but not received within "
                    f"{self.end_idle_s:g} s of the producers' end): {missing}; "
                    f"{self.bag.message_count} messages in {self.bag.directory}")

        def close(self) -> None:
            if not self.bag.closed:
                self.bag.close()
                self.reporter.publish(finished=True)
            self.done = True

    return RecorderNode()


def main(args=None) -> int:
    return spin_node(make_node, args)


if __name__ == "__main__":
    sys.exit(main())
