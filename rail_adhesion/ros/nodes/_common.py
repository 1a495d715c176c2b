"""Shared plumbing of the nodes: environment, QoS, YAML parameters, stream status, spinning."""

from __future__ import annotations

import gc
import math
import os
import re
import signal
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import NamedTuple

from rail_adhesion.io.cdr import CdrReader
from rail_adhesion.io.topics import QOS, STATUS


def ros_environment() -> None:
    """Keep DDS discovery on this machine unless the caller chose otherwise.

    Kilted ignores ROS_LOCALHOST_ONLY; ROS_AUTOMATIC_DISCOVERY_RANGE is read by rcl at init, so it
    must be in the environment before rclpy.init().
    """
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")


def qos_profile(kind: str):
    """rclpy QoS profile of a :data:`rail_adhesion.io.topics.QOS` entry."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    spec = QOS[kind]
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST if spec.history == "keep_last" else HistoryPolicy.KEEP_ALL,
        depth=spec.depth,
        reliability=(ReliabilityPolicy.RELIABLE if spec.reliability == "reliable"
                     else ReliabilityPolicy.BEST_EFFORT),
        durability=(DurabilityPolicy.TRANSIENT_LOCAL if spec.durability == "transient_local"
                    else DurabilityPolicy.VOLATILE),
    )


# -- parameters -------------------------------------------------------------------------------

def flatten(tree: dict, prefix: str = "") -> dict:
    out = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, name + "."))
        else:
            out[name] = value
    return out


def unflatten(flat: dict) -> dict:
    tree: dict = {}
    for name, value in flat.items():
        node = tree
        *parents, leaf = name.split(".")
        for p in parents:
            node = node.setdefault(p, {})
        node[leaf] = value
    return tree


def read_ros_parameters(path: Path, node_name: str) -> dict:
    """The ``<node>: ros__parameters:`` mapping of a parameter file (nested, as written)."""
    import yaml

    data = yaml.safe_load(Path(path).read_text()) or {}
    try:
        return dict(data[node_name]["ros__parameters"])
    except (KeyError, TypeError):
        raise ValueError(f"{path}: no '{node_name}: ros__parameters:' section") from None


_KEY_LINE = re.compile(r"^(?P<indent> *)(?P<key>[A-Za-z0-9_]+):(?P<value>[^#]*)(#\s?(?P<doc>.*))?$")
_COMMENT_LINE = re.compile(r"^ +#\s?(?P<doc>.*)$")


def parameter_descriptions(path: Path, node_name: str) -> dict[str, str]:
    """The comment written next to each key of a ``<node>: ros__parameters:`` file (and its
    continuation lines), by dotted parameter name: the parameter's description."""
    docs: dict[str, str] = {}
    section_docs: dict[str, str] = {}
    stack: list[tuple[int, str]] = []
    last = None
    for line in Path(path).read_text().splitlines():
        match = _KEY_LINE.match(line)
        if match:
            indent = len(match["indent"])
            while stack and stack[-1][0] >= indent:
                stack.pop()
            stack.append((indent, match["key"]))
            keys = [k for _, k in stack]
            last = None
            if keys[:2] == [node_name, "ros__parameters"] and len(keys) > 2:
                last = ".".join(keys[2:])
                docs[last] = (match["doc"] or "").strip()
                if not match["value"].strip():
                    section_docs[last] = docs[last]  # a mapping: its doc describes its keys
            continue
        comment = _COMMENT_LINE.match(line)
        if comment and last is not None:
            docs[last] = (docs[last] + " " + comment["doc"].strip()).strip()
        elif line.strip() and not line.lstrip().startswith("-"):
            last = None
    for name in list(docs):
        if name in section_docs and any(k.startswith(name + ".") for k in docs):
            del docs[name]
        elif not docs[name]:
            parts = name.split(".")
            context = [section_docs.get(".".join(parts[:i]), "") for i in range(1, len(parts))]
            docs[name] = " | ".join(c for c in context if c) + f" ({parts[-1]})"
    return docs


def declare_tree(node, defaults: dict, descriptions: dict | None = None) -> dict:
    """Declare every (flattened) key of ``defaults`` as a parameter and return the values in
    force (defaults overridden by --params-file / -p), as a nested dict.

    The types come from the defaults; rclpy refuses an override of another type.
    """
    from rcl_interfaces.msg import ParameterDescriptor

    descriptions = descriptions or {}
    values = {}
    for name, default in flatten(defaults).items():
        descriptor = ParameterDescriptor(description=descriptions.get(name, ""))
        nullable = default is None
        if nullable:
            default = ""  # YAML null ("use the built-in choice") is the empty string here
        elif isinstance(default, list) and not default:
            default = [""]  # an empty list has no type; string list by convention
        value = node.declare_parameter(name, default, descriptor).value
        values[name] = None if nullable and value == "" else value
    return unflatten(values)


def declare_from_file(node, file_name: str, node_name: str,
                      extra: dict[str, tuple] | None = None) -> dict:
    """Declare the parameters of ``config/<file_name>`` (``<node_name>: ros__parameters:``),
    described by the file's comments, plus ``extra`` = {name: (default, description)}."""
    path = share_config(file_name)
    defaults = read_ros_parameters(path, node_name)
    docs = parameter_descriptions(path, node_name)
    for name, (default, doc) in (extra or {}).items():
        defaults[name] = default
        docs[name] = doc
    return declare_tree(node, defaults, docs)


def share_config(name: str) -> Path:
    from rail_adhesion.config import default_config_dir

    return default_config_dir() / name


# -- stream status (flow control and end of stream) -------------------------------------------

class StreamReporter:
    """Publishes this node's :data:`STATUS` (counts per topic, newest stamp, finished).

    A consumer announces itself only from its timer (the first :meth:`heartbeat`), once its
    executor takes its messages: producers start on the consumers' statuses, and what reaches
    a subscription before its executor does comes out topic by topic, a burst each, which
    overflows the estimator's reorder window (the late messages are lost)."""

    def __init__(self, node, name: str, topics: Iterable[str], every: int = 25,
                 publishers: dict | None = None) -> None:
        from rail_adhesion_msgs.msg import StreamStatus

        self._cls = StreamStatus
        self.node = node
        self.name = name
        self.counts = dict.fromkeys(topics, 0)
        self.publishers = dict(publishers or {})  # published topic → rclpy publisher
        self._matched: list[int] = []
        self._readers: list[int] = []
        self.every = max(1, int(every))
        self.stamp_ns = 0
        self.finished = False
        self._since = 0
        self._announced = False  # no status yet: the first heartbeat publishes one
        self.publisher = node.create_publisher(StreamStatus, STATUS.name, qos_profile("status"))

    def count(self, topic: str, stamp_ns: int | None = None, n: int = 1) -> None:
        self.counts[topic] = self.counts.get(topic, 0) + n
        if stamp_ns is not None and stamp_ns > self.stamp_ns:
            self.stamp_ns = stamp_ns
        self._since += n

    def count_each(self, topics: Iterable[str], stamp_ns: int) -> None:
        """One message of stamp ``stamp_ns`` on each of ``topics`` (already in ``counts``)."""
        counts = self.counts
        for topic in topics:
            counts[topic] += 1
            self._since += 1
        if stamp_ns > self.stamp_ns:
            self.stamp_ns = stamp_ns

    def progress(self, stamp_ns: int | None = None) -> None:
        """Publish when ``every`` messages have been counted since the last report."""
        if stamp_ns is not None and stamp_ns > self.stamp_ns:
            self.stamp_ns = stamp_ns
        if self._since >= self.every:
            self.publish()

    def _subscriptions(self) -> list[int]:
        return [p.get_subscription_count() for p in self.publishers.values()]

    def _publishers(self) -> list[int]:
        """Matched publishers (reader side) of each consumed topic, 0 for published ones."""
        matched = dict.fromkeys(self.counts, 0)
        for sub in self.node.subscriptions:
            if sub.topic_name in matched and sub.topic_name not in self.publishers:
                matched[sub.topic_name] += sub.get_publisher_count()
        return list(matched.values())

    def heartbeat(self) -> None:
        """Publish if anything was counted, or a link matched, since the last report (call
        from a timer): progress is seen even when fewer than ``every`` messages arrive (flow
        control), and producers learn when the graph is fully connected."""
        if (not self._announced or self._since > 0 or self._subscriptions() != self._matched
                or self._publishers() != self._readers):
            self.publish()

    def publish(self, finished: bool = False) -> None:
        from rail_adhesion.io.messages import stamp

        self.finished = self.finished or finished
        msg = self._cls()
        msg.header.stamp = stamp(self.stamp_ns)
        msg.header.frame_id = self.name
        msg.node = self.name
        msg.finished = self.finished
        msg.topics = list(self.counts)
        msg.counts = [int(c) for c in self.counts.values()]
        self._matched = self._subscriptions()
        self._readers = self._publishers()
        msg.published_topics = list(self.publishers)
        msg.subscriptions = self._matched
        msg.publishers = self._readers
        self.publisher.publish(msg)
        self._since = 0
        self._announced = True


class StatusView(NamedTuple):
    """The StreamStatus fields a :class:`StreamMonitor` keeps (stamp in integer ns)."""

    node: str
    stamp_ns: int
    finished: bool
    topics: list[str]
    counts: list[int]
    published_topics: list[str]
    subscriptions: list[int]
    publishers: list[int]

    @classmethod
    def of_message(cls, msg) -> StatusView:
        """From a rosidl StreamStatus."""
        stamp = msg.header.stamp
        return cls(msg.node, stamp.sec * 1_000_000_000 + stamp.nanosec, bool(msg.finished),
                   list(msg.topics), [int(c) for c in msg.counts], list(msg.published_topics),
                   [int(c) for c in msg.subscriptions], [int(c) for c in msg.publishers])


def read_status(data: bytes, skip_node: str | None = None) -> StatusView | None:
    """A StreamStatus from its CDR bytes, field by field (:class:`rail_adhesion.io.cdr.CdrReader`,
    in the order of msg_defs/msg/StreamStatus.msg); None if it comes from ``skip_node`` (read
    no further). Raises ValueError for bytes it cannot read."""
    r = CdrReader(data)
    sec, nanosec = r.int32(), r.uint32()
    r.string()  # header.frame_id
    node = r.string()
    if node == skip_node:
        return None
    return StatusView(node, sec * 1_000_000_000 + nanosec, r.boolean(), r.strings(),
                      r.uint64s(), r.strings(), r.uint32s(), r.uint32s())


class StreamMonitor:
    """Latest status of every other node: who is up, who has finished, how far they are.

    Statuses are taken raw and read field by field (:func:`read_status`; its own, a quarter
    of them in a four-node graph, no further than the node name): they arrive tens of times a
    second from every node, and building each as a rosidl object cost more than the rest of
    their handling."""

    def __init__(self, node, own_name: str, on_finished: Callable[[], None] | None = None
                 ) -> None:
        """``on_finished``: called when a node's first finished status arrives — a consumer
        checks for its end of stream then rather than at its next timer tick (the end goes
        down a chain of nodes, a tick each)."""
        from rail_adhesion_msgs.msg import StreamStatus

        self._cls = StreamStatus
        self.own_name = own_name
        self.on_finished = on_finished
        self.latest: dict[str, StatusView] = {}
        node.create_subscription(StreamStatus, STATUS.name, self._on_status,
                                 qos_profile("status"), raw=True)

    def _on_status(self, data: bytes) -> None:
        try:
            status = read_status(data, skip_node=self.own_name)
        except ValueError:  # not the layout read_status knows (another encapsulation)
            from rclpy.serialization import deserialize_message

            status = StatusView.of_message(deserialize_message(data, self._cls))
            if status.node == self.own_name:
                status = None
        if status is None:
            return
        before = self.latest.get(status.node)
        self.latest[status.node] = status
        if (status.finished and self.on_finished is not None
                and (before is None or not before.finished)):
            self.on_finished()

    def seen(self, name: str) -> bool:
        return name in self.latest

    def finished(self, name: str) -> bool:
        msg = self.latest.get(name)
        return bool(msg and msg.finished)

    def stamp_ns(self, name: str) -> int:
        msg = self.latest.get(name)
        return -1 if msg is None else msg.stamp_ns

    def counts(self, name: str) -> dict[str, int]:
        msg = self.latest.get(name)
        return {} if msg is None else dict(zip(msg.topics, msg.counts, strict=False))

    def ready(self, consumers: Iterable[str], publishers: dict) -> bool:
        """A producer may start: every consumer has reported, each of the producer's
        ``publishers`` (topic → rclpy publisher) is matched by as many subscriptions as
        consumers that listed the topic in their status, each consumer's own published topics
        likewise, and every consumer's readers have matched every node that publishes what
        they read."""
        consumers = list(consumers)
        if not all(self.seen(c) for c in consumers):
            return False
        wanted: dict[str, int] = {}  # consumed topic → number of consumers reading it
        for consumer in consumers:
            published = set(self.latest[consumer].published_topics)
            for topic in self.counts(consumer):
                if topic not in published:
                    wanted[topic] = wanted.get(topic, 0) + 1
        if not all(publishers[t].get_subscription_count() >= n
                   for t, n in wanted.items() if t in publishers):
            return False
        # downstream links too: each consumer's own outputs must reach the consumers of them
        for consumer in consumers:
            msg = self.latest[consumer]
            for topic, matched in zip(msg.published_topics, msg.subscriptions, strict=False):
                if matched < wanted.get(topic, 0):
                    return False
        # and the reader side of every link: matching is not symmetric, and a reader that has
        # not matched a writer yet drops what it sends (volatile: lost for good)
        writers: dict[str, int] = dict.fromkeys(publishers, 1)  # topic → publishing nodes
        for consumer in consumers:
            for topic in self.latest[consumer].published_topics:
                writers[topic] = writers.get(topic, 0) + 1
        for consumer in consumers:
            msg = self.latest[consumer]
            for topic, matched in zip(msg.topics, msg.publishers, strict=False):
                if matched < writers.get(topic, 0) and topic not in msg.published_topics:
                    return False
        return True

    def behind(self, consumers: Iterable[str], t_ns: int, lead_ns: int) -> bool:
        """True if some consumer has not processed up to ``t_ns − lead_ns`` yet (flow
        control: the producer must wait before publishing stamp ``t_ns``)."""
        return t_ns > self.horizon(consumers, lead_ns)

    def horizon(self, consumers: Iterable[str], lead_ns: int) -> float:
        """The last stamp a producer may publish now: ``lead_ns`` past the slowest consumer
        (:meth:`behind`); infinite without consumers."""
        return min((self.stamp_ns(c) for c in consumers), default=math.inf) + lead_ns

    def all_finished(self, names: Iterable[str]) -> bool:
        return all(self.finished(n) for n in names)

    def complete(self, producers: Iterable[str], received: dict[str, int]) -> bool:
        """True when every producer has finished and every message it announced on a topic
        in ``received`` has arrived."""
        producers = list(producers)
        return self.all_finished(producers) and not self.shortfall(producers, received)

    def shortfall(self, producers: Iterable[str], received: dict[str, int]) -> dict[str, int]:
        """Messages the producers announced on the topics in ``received`` that have not
        arrived, per topic."""
        missing: dict[str, int] = {}
        for name in producers:
            for topic, count in self.counts(name).items():
                if topic in received and received[topic] < count:
                    missing[topic] = max(missing.get(topic, 0), count - received[topic])
        return missing

    def ended(self, producers: Iterable[str], received: dict[str, int], idle_s: float,
              last_arrival_s: float) -> dict[str, int] | None:
        """End of this node's input: ``{}`` when :meth:`complete`; the shortfall per topic
        when every producer has finished but announced messages are missing and nothing has
        arrived for ``idle_s`` (> 0) since ``last_arrival_s`` (monotonic) — lost in
        transport, which at real-time pace can happen (producers do not wait for a consumer
        more than the queue depth behind); None while the stream goes on."""
        producers = list(producers)
        if not self.all_finished(producers):
            return None
        missing = self.shortfall(producers, received)
        if not missing:
            return {}
        if idle_s > 0 and time.monotonic() - last_arrival_s > idle_s:
            return missing
        return None


#: The ``end_idle_s`` parameter of every node that ends with its producers' stream.
END_IDLE_PARAMETER = (10.0, "[s] once every producer has finished, end when nothing has arrived "
                            "for this long even if announced messages are missing (lost in "
                            "transport), and log the shortfall per topic; 0 = wait for every "
                            "announced message")


#: The ``niceness`` parameter of the nodes off the sensor-to-estimate path (recorder, detector).
NICENESS_PARAMETER = (10, "[-] added to the nice value of this node's process when it runs as "
                          "its own executable (a node sharing a process leaves the process "
                          "alone): off the sensor-to-estimate path, it yields the CPU to the "
                          "simulator and the estimator under contention (live 1 kHz on two "
                          "cores: p99 latency ≈ 2 ms instead of ≈ 5 ms, docs/performance.md); "
                          "0..19, 0 = unchanged")


def apply_niceness(node) -> None:
    """Lower this process's priority by the node's ``niceness`` parameter, if it has one
    (:data:`NICENESS_PARAMETER`); raises ValueError outside 0..19."""
    if not node.has_parameter("niceness"):
        return
    value = node.get_parameter("niceness").value
    if not isinstance(value, int) or isinstance(value, bool) or not 0 <= value <= 19:
        raise ValueError(f"parameter niceness: an integer in 0..19 (got {value!r})")
    if value:
        os.nice(value)


def end_idle_s(value) -> float:
    """The validated ``end_idle_s`` parameter (finite, >= 0)."""
    v = float(value)
    if not (math.isfinite(v) and v >= 0):
        raise ValueError(f"parameter end_idle_s: must be >= 0 (got {value})")
    return v


# -- output guard -----------------------------------------------------------------------------

#: Fields whose message definition gives NaN a meaning ("not fitted", "no geographic origin").
DOCUMENTED_NAN = frozenset({"slope_ratio_lateral", "slope_ratio_longitudinal", "min_slope_ratio",
                            "latitude_deg", "longitude_deg", "end_latitude_deg",
                            "end_longitude_deg", "response_log_likelihood", "response_nis"})


_FLOAT_TYPES = ("double", "float")
_float_field_cache: dict[tuple[type, frozenset], tuple[list[str], list[str]]] = {}


def _float_fields(cls, allowed: frozenset) -> tuple[list[str], list[str]]:
    """(scalar, array) floating-point top-level fields of a message class, from its type map
    (cached: the check runs on every published estimate)."""
    key = (cls, allowed)
    if key not in _float_field_cache:
        scalars, arrays = [], []
        for name, typ in cls.get_fields_and_field_types().items():
            if name in allowed:
                continue
            base = typ.split("[")[0].removeprefix("sequence<").rstrip(">").split(",")[0]
            if base in _FLOAT_TYPES:
                (arrays if ("[" in typ or typ.startswith("sequence<")) else scalars).append(name)
        _float_field_cache[key] = (scalars, arrays)
    return _float_field_cache[key]


def nonfinite_fields(msg, allowed: frozenset = DOCUMENTED_NAN) -> list[str]:
    """Names of the floating-point fields of ``msg`` (scalars and arrays, top level) that hold
    NaN or ±inf, except the ``allowed`` ones whose definition documents NaN."""
    import math

    import numpy as np

    scalars, arrays = _float_fields(type(msg), allowed)
    bad = [n for n in scalars if not math.isfinite(getattr(msg, n))]
    for n in arrays:
        value = getattr(msg, n)
        if len(value) and not np.isfinite(np.asarray(value, float)).all():
            bad.append(n)
    return bad


class NonfiniteScreen:
    """:func:`nonfinite_fields` on a message's numbers before they are encoded, flat as
    :meth:`rail_adhesion.io.cdr.MessageCodec.encode_flat` takes them: ``names[i]`` has
    ``sizes[i]`` numbers; integers and flags count as finite.

    Screened first by one sum of the checked numbers per run of checked fields (finite
    unless one of them is NaN/±inf or the sum overflows); only then field by field."""

    def __init__(self, names, sizes, allowed: frozenset = DOCUMENTED_NAN) -> None:
        if len(names) != len(sizes):
            raise ValueError(f"{len(names)} names for {len(sizes)} sizes")
        self._fields: list[tuple[str, int, int]] = []  # checked: (name, first, end)
        self._runs: list[list[int]] = []  # [first, end) of consecutive checked fields
        at = 0
        for name, size in zip(names, sizes, strict=True):
            if name not in allowed:
                self._fields.append((name, at, at + size))
                if self._runs and self._runs[-1][1] == at:
                    self._runs[-1][1] = at + size
                else:
                    self._runs.append([at, at + size])
            at += size
        self.size = at

    def __call__(self, numbers) -> list[str]:
        """Names of the checked fields holding NaN or ±inf ([] if none)."""
        total = 0.0
        for lo, hi in self._runs:
            total += sum(numbers[lo:hi])
        if math.isfinite(total):
            return []
        return [name for name, lo, hi in self._fields
                if not all(map(math.isfinite, numbers[lo:hi]))]


class ProducerPhase:
    """Start and end of a producer node (simulator, replay): it starts once its consumers are
    up and every link of the graph is matched, and after its last message waits for them to
    report that they have finished — or gives up after the configured timeouts."""

    WAITING, RUNNING, GAVE_UP = "waiting", "running", "gave up"

    def __init__(self, monitor: StreamMonitor, consumers: Iterable[str], start_timeout_s: float,
                 linger_s: float) -> None:
        self.monitor = monitor
        self.consumers = list(consumers)
        self.start_timeout_s = start_timeout_s
        self.linger_s = linger_s
        self.created = time.monotonic()
        self.started: float | None = None
        self.finished_at: float | None = None

    def start(self, publishers: dict) -> str:
        """WAITING, RUNNING (from now on) or GAVE_UP (the consumers never appeared)."""
        if self.started is not None:
            return self.RUNNING
        if self.monitor.ready(self.consumers, publishers):
            self.started = time.monotonic()
            return self.RUNNING
        if time.monotonic() - self.created > self.start_timeout_s:
            return self.GAVE_UP
        return self.WAITING

    def end(self) -> bool | None:
        """Call after the last message, repeatedly: None while waiting for the consumers, True
        once they have all finished, False when they did not within ``linger_s``."""
        if self.finished_at is None:
            self.finished_at = time.monotonic()
        if self.monitor.all_finished(self.consumers):
            return True
        if time.monotonic() - self.finished_at > self.linger_s:
            return False
        return None


# -- diagnostics ------------------------------------------------------------------------------

class Diagnostics:
    """One DiagnosticStatus per node on /diagnostics, about once a second.

    Every status carries the node's processing rate (``rate_hz``: messages handled per second
    since the last status) and delay (``delay_ms_mean`` / ``delay_ms_max``: from the arrival of
    the input to the end of its processing), fed by :meth:`tick`.
    """

    def __init__(self, node, name: str, period_s: float = 1.0) -> None:
        from diagnostic_msgs.msg import DiagnosticArray

        from rail_adhesion.io.topics import DIAGNOSTICS

        self.node = node
        self.name = name
        self.publisher = node.create_publisher(DiagnosticArray, DIAGNOSTICS.name,
                                               qos_profile("stream"))
        self.period_s = period_s
        self._last = 0.0
        self._start = time.monotonic()
        self._window_start = self._start
        self._count = 0
        self._delay_sum = 0.0
        self._delay_n = 0
        self._delay_max = 0.0

    def tick(self, delay_s: float | None = None, n: int = 1) -> None:
        """Count ``n`` handled messages; ``delay_s`` = arrival-to-done time of this one."""
        self._count += n
        if delay_s is not None:
            self._delay_sum += delay_s
            self._delay_n += 1
            self._delay_max = max(self._delay_max, delay_s)

    def _rate_and_delay(self) -> dict:
        now = time.monotonic()
        elapsed = max(now - self._window_start, 1e-9)
        out = {"rate_hz": f"{self._count / elapsed:.1f}"}
        if self._delay_n:
            out["delay_ms_mean"] = f"{1e3 * self._delay_sum / self._delay_n:.3f}"
            out["delay_ms_max"] = f"{1e3 * self._delay_max:.3f}"
        self._window_start = now
        self._count = self._delay_n = 0
        self._delay_sum = self._delay_max = 0.0
        return out

    def due(self) -> bool:
        """Whether a status is due (one per ``period_s``): build it only then."""
        return time.monotonic() - self._last >= self.period_s

    def maybe_publish(self, stamp_ns: int, level: int, message: str, values: dict) -> None:
        if self.due():
            self.publish(stamp_ns, level, message, values)

    def publish(self, stamp_ns: int, level: int, message: str, values: dict) -> None:
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

        from rail_adhesion.io.messages import stamp

        self._last = time.monotonic()
        array = DiagnosticArray()
        array.header.stamp = stamp(stamp_ns)
        status = DiagnosticStatus(level=bytes([level]), name=f"rail_adhesion/{self.name}",
                                  message=message, hardware_id=self.name)
        values = {**self._rate_and_delay(), **values}
        status.values = [KeyValue(key=str(k), value=str(v)) for k, v in values.items()]
        array.status = [status]
        self.publisher.publish(array)


# -- spinning ---------------------------------------------------------------------------------

def make_executor(context):
    """The fastest executor rclpy offers here (EventsExecutor), else the single-threaded one."""
    try:
        from rclpy.experimental import EventsExecutor

        return EventsExecutor(context=context)
    except Exception:  # pragma: no cover - depends on the rclpy build
        from rclpy.executors import SingleThreadedExecutor

        return SingleThreadedExecutor(context=context)


def spin_until(executor, node, done: Callable[[], bool], timeout_s: float | None = None,
               period_s: float = 0.05) -> bool:
    """Spin ``executor`` in its own loop until ``done()`` (checked by a timer on ``node`` every
    ``period_s``) or the timeout; True if ``done()`` was met.

    The executor's own loop, not ``spin_once`` calls from Python: the EventsExecutor then
    dispatches every message in C++, which leaves only the callbacks themselves in Python (a
    ``spin_once`` round trip costs a few µs per message, at eleven deliveries per sample).
    ``done()`` must not raise; Python signal handlers run at the latest at its next check.
    """
    from rclpy.task import Future

    finished = Future()
    deadline = None if timeout_s is None else time.monotonic() + timeout_s

    def check() -> None:
        if finished.done():
            return
        if done():
            finished.set_result(True)
        elif deadline is not None and time.monotonic() > deadline:
            finished.set_result(False)

    timer = node.create_timer(period_s, check)
    try:
        check()
        while not finished.done() and node.context.ok():
            # returns as soon as the check completes the future (the experimental
            # EventsExecutor never returns without a timeout, so a long finite one)
            executor.spin_until_future_complete(finished, timeout_sec=3600.0)
    finally:
        node.destroy_timer(timer)
    return bool(finished.done() and finished.result())


def spin_nodes(context, nodes: Sequence, until: Callable[[], bool] | None = None,
               timeout_s: float | None = None) -> bool:
    """Spin ``nodes`` on one executor until ``until()`` (or every node's ``done``), a signal,
    or the timeout. Returns True if the stop condition was met."""
    import rclpy

    executor = make_executor(context)
    for node in nodes:
        executor.add_node(node)
    stop = {"signal": False}

    def on_signal(signum, frame):
        stop["signal"] = True

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    reached = {"done": False}
    done = until or (lambda: all(getattr(n, "done", False) for n in nodes))

    def finished() -> bool:
        if stop["signal"] or not rclpy.ok(context=context):
            return True
        reached["done"] = bool(done())
        return reached["done"]

    try:
        spin_until(executor, nodes[0], finished, timeout_s)
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        for node in nodes:
            executor.remove_node(node)
        executor.shutdown()
    return reached["done"]


def spin_node(make_node: Callable, args: Sequence[str] | None = None) -> int:
    """Entry point of a node executable: init, build the node, spin until SIGINT/SIGTERM or
    until the node sets ``done``; ``node.close()`` runs on every exit path."""

    def build(context, nodes: list) -> None:
        nodes.append(make_node(context))
        apply_niceness(nodes[0])  # the node's own process only

    return run_nodes(build, args)


def run_nodes(build: Callable, args: Sequence[str] | None = None) -> int:
    """Init rclpy with ``args`` (default ``sys.argv``); ``build(context, nodes)`` appends the
    nodes it makes to ``nodes`` and returns the stop condition (None: every node's
    ``done``); spin them on one executor until it holds or SIGINT/SIGTERM. Each node's
    ``close()`` runs on every exit path, in reverse order. A ValueError from ``build``
    (invalid parameter or configuration) is reported in one line, exit code 2."""
    ros_environment()
    import rclpy

    argv = list(sys.argv if args is None else args)
    context = rclpy.Context()
    rclpy.init(args=argv, context=context)
    nodes: list = []
    # a signal during the set-up is noted and acted on once it is done: raised as
    # KeyboardInterrupt it could land in a ctypes callback (numba loading compiled code),
    # which swallows it, and the node would then run on
    stopped = {"signal": False}

    def on_signal(signum, frame):
        stopped["signal"] = True

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        try:
            until = build(context, nodes)
        except ValueError as exc:  # invalid parameter or configuration: say why, exit 2
            print(f"{Path(argv[0]).name}: {exc}", file=sys.stderr)
            return 2
        # what the set-up allocated (configs, tracks, models, imports) will live as long as
        # the nodes: keep it out of the cyclic collector, whose full passes over it would
        # otherwise pause the stream now and then (no collection first: the producers may
        # already be sending)
        gc.freeze()
        # "ready" per node: for the operator, and the process's first log line costs ≈ 10 ms
        # (the logging's own set-up) — here, not at a node's first event mid-stream
        for node in nodes:
            node.get_logger().info("ready")
        if not stopped["signal"]:
            done = until or (lambda: all(getattr(n, "done", False) for n in nodes))
            spin_nodes(context, nodes, lambda: stopped["signal"] or done())
    except KeyboardInterrupt:
        pass
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        for node in reversed(nodes):
            close = getattr(node, "close", None)
            if close is not None:
                close()
            node.destroy_node()
        if context.ok():
            rclpy.shutdown(context=context)
    return 0
