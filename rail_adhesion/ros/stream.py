"""The stream between the nodes, on /pipeline/status: each node's status (counts per topic,
newest stamp, finished), the other nodes' as read by a node, a producer's start and end, and a
consumer's end of input.

Flow control and end of stream rest on these statuses alone: a producer starts once every
consumer has reported and every link is matched, runs at most ``lead_s`` ahead of its slowest
consumer, and a consumer's input ends when its producers have finished and what they announced
has arrived (or, after ``end_idle_s`` without progress on the short topics, with the
shortfall reported on /diagnostics: :meth:`ConsumerStream.loss`).

Watchdog (docs/reliability.md "Hangs"): every node sends its status at least every
:data:`KEEPALIVE_S`, so silence means a node is gone. A consumer that has received everything
its producers announced is caught up with them and reports their stamp as its progress, even
when it publishes nothing (an estimator that drops a gap's or a NaN stream's stamps must not
hold the producer back). A node silent for :data:`LOST_AFTER_S` is lost: a producer stops
waiting for it, a consumer ends its input without it; both say so in an error line.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable
from typing import NamedTuple

from rail_adhesion_msgs.msg import StreamStatus
from rclpy.serialization import deserialize_message

from rail_adhesion.io.cdr import CdrReader
from rail_adhesion.io.messages import stamp
from rail_adhesion.io.topics import STATUS
from rail_adhesion.ros.names import local, relative
from rail_adhesion.ros.qos import qos_profile

KEEPALIVE_S = 1.0  # a status at least this often, changed or not
LOST_AFTER_S = 10.0  # a node not heard for this long (while this one kept running) is lost
_PAUSE_S = 2.0  # a gap this long in this node's own checks: its executor was held up, and
# what it did not hear meanwhile says nothing about the others (their times are reset)


class StreamReporter:
    """Publishes this node's :data:`STATUS` (counts per topic, newest stamp, finished).

    A consumer announces itself only from its timer (the first :meth:`heartbeat`), once its
    executor takes its messages: producers start on the consumers' statuses, and what reaches
    a subscription before its executor does comes out topic by topic, a burst each, which
    overflows the estimator's reorder window (the late messages are lost)."""

    def __init__(self, node, name: str, topics: Iterable[str], every: int = 25,
                 publishers: dict | None = None) -> None:
        self.node = node
        self.name = name
        self.counts = dict.fromkeys(topics, 0)
        self.publishers = dict(publishers or {})  # published topic → rclpy publisher
        self._matched: list[int] = []
        self._readers: list[int] = []
        self.every = max(1, int(every))
        self.stamp_ns = 0
        self.caught_up_ns = 0  # the producers' stamp, once everything they sent has arrived
        self.finished = False
        self._since = 0
        self._sent_at = -math.inf
        self._announced = False  # no status yet: the first heartbeat publishes one
        self.publisher = node.create_publisher(StreamStatus, relative(STATUS.name),
                                               qos_profile("status"))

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
            name = local(self.node, sub.topic_name)
            if name in matched and name not in self.publishers:
                matched[name] += sub.get_publisher_count()
        return list(matched.values())

    def heartbeat(self) -> None:
        """Publish if anything was counted, or a link matched, since the last report (call
        from a timer): progress is seen even when fewer than ``every`` messages arrive (flow
        control), and producers learn when the graph is fully connected."""
        if (not self._announced or self._since > 0 or self._subscriptions() != self._matched
                or self._publishers() != self._readers
                or time.monotonic() - self._sent_at > KEEPALIVE_S):
            self.publish()

    def publish(self, finished: bool = False) -> None:
        self.finished = self.finished or finished
        msg = StreamStatus()
        msg.header.stamp = stamp(max(self.stamp_ns, self.caught_up_ns))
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
        self._sent_at = time.monotonic()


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

    def __init__(self, node, own_name: str, on_news: Callable[[], None] | None = None
                 ) -> None:
        """``on_news``: called when a node's first status, or its first finished status,
        arrives — a consumer checks then rather than at its next timer tick (the end goes down
        a chain of nodes, at a tick each; a producer's first word must be in before its first
        message, which the estimator's reorder buffer waits for on that word)."""
        self.own_name = own_name
        self.on_news = on_news
        self.latest: dict[str, StatusView] = {}
        self.heard: dict[str, float] = {}  # node → monotonic time of its latest status
        self._awake = time.monotonic()
        self.producer: StreamReporter | None = None  # set by a ProducerStream: its own status
        node.create_subscription(StreamStatus, relative(STATUS.name), self._on_status,
                                 qos_profile("status"), raw=True)

    def _on_status(self, data: bytes) -> None:
        try:
            status = read_status(data, skip_node=self.own_name)
        except ValueError:  # not the layout read_status knows (another encapsulation)
            status = StatusView.of_message(deserialize_message(data, StreamStatus))
            if status.node == self.own_name:
                status = None
        if status is None:
            return
        before = self.latest.get(status.node)
        self.latest[status.node] = status
        self.heard[status.node] = time.monotonic()
        if self.on_news is not None and (
                before is None or (status.finished and not before.finished)):
            self.on_news()

    def seen(self, name: str) -> bool:
        return name in self.latest

    def awake(self) -> None:
        """Call from this node's periodic check: after a pause of its own (a long callback,
        CPU starvation) the others' silence is not held against them."""
        now = time.monotonic()
        if now - self._awake > _PAUSE_S:
            self.heard = dict.fromkeys(self.heard, now)
        self._awake = now

    def lost(self, names: Iterable[str]) -> dict[str, float]:
        """Nodes of ``names`` heard once, not finished, silent for more than LOST_AFTER_S:
        name → seconds of silence."""
        now = time.monotonic()
        return {n: now - self.heard[n] for n in names
                if n in self.heard and not self.finished(n)
                and now - self.heard[n] > LOST_AFTER_S}

    def caught_up(self, producers: Iterable[str], received: dict[str, int]) -> int | None:
        """The slowest producer's stamp if every message they announced on the topics in
        ``received`` has arrived (nothing is on its way: this node is as far as they are),
        else None."""
        producers = list(producers)
        if not producers or not all(self.seen(p) for p in producers):
            return None
        if self.shortfall(producers, received):
            return None
        return min(self.stamp_ns(p) for p in producers)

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
        (:meth:`behind`); infinite without consumers (finished ones do not count), and
        infinite when every consumer has caught up with all this producer has published
        (nothing in flight: a stamp far ahead, a time jump, must not wait for a progress that
        only it can bring)."""
        # a consumer that has ended its input takes nothing more: it paces no one (a detector
        # whose estimator was killed ends, its progress frozen, and held the simulator)
        consumers = [c for c in consumers if not self.finished(c)]
        own = self.producer
        if (own is not None and consumers and any(own.counts.values())
                and all(self.stamp_ns(c) >= own.stamp_ns for c in consumers)):
            return math.inf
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
              quiet_since_s: Callable[[dict[str, int]], float]) -> dict[str, int] | None:
        """End of this node's input: ``{}`` when :meth:`complete`; the shortfall per topic
        when every producer has finished but announced messages are missing and the missing
        topics have made no progress for ``idle_s`` (> 0) since ``quiet_since_s(missing)``
        (monotonic: the later of their producers' end and their last message) — lost in
        transport, which under load can happen (a reliable writer's history is bounded);
        None while the stream goes on."""
        producers = list(producers)
        if not self.all_finished(producers):
            return None
        missing = self.shortfall(producers, received)
        if not missing:
            return {}
        if idle_s > 0 and time.monotonic() - quiet_since_s(missing) > idle_s:
            return missing
        return None


class ProducerStream:
    """The stream side of a producer node (simulator, replay): its status, the other nodes'
    statuses, its start and its end.

    A producer announces itself at once (consumers wait for no one; it waits for them), starts
    once its consumers are up and every link of the graph is matched (:meth:`start`), keeps
    within a lead of its slowest consumer (:meth:`StreamMonitor.horizon`,
    :meth:`StreamMonitor.behind`), and after its last message announces its end and waits for
    the consumers to report that they have finished (:meth:`end`) — or gives up after the
    configured timeouts."""

    WAITING, RUNNING, GAVE_UP = "waiting", "running", "gave up"

    def __init__(self, node, publishers: dict, consumers: Iterable[str], *,
                 start_timeout_s: float, linger_s: float, every: int = 500) -> None:
        """``publishers``: published topic → rclpy publisher, the topics counted in the
        status."""
        name = node.get_name()
        self.publishers = publishers
        self.reporter = StreamReporter(node, name, publishers, every=every,
                                       publishers=publishers)
        self.monitor = StreamMonitor(node, name)
        self.monitor.producer = self.reporter
        self.consumers = [c for c in consumers if c]
        self.start_timeout_s = start_timeout_s
        self.linger_s = linger_s
        self.created = time.monotonic()
        self.started: float | None = None
        self.finished_at: float | None = None
        self.lost: dict[str, float] = {}
        self._node = node
        self.reporter.publish()
        node.create_timer(KEEPALIVE_S / 2, self._watch)

    def _watch(self) -> None:
        """Keepalive, and stop waiting for a consumer that has gone silent (killed, hung):
        removed from :attr:`consumers` (the list the node paces itself by), with an error."""
        self.reporter.heartbeat()
        self.monitor.awake()
        for name, silent_s in self.monitor.lost(self.consumers).items():
            self.consumers.remove(name)
            self.lost[name] = silent_s
            self._node.get_logger().error(
                f"consumer {name} silent for {silent_s:.0f} s (stopped or hung): no longer "
                f"waiting for it; the other consumers go on")

    def loss(self) -> tuple[int, str, dict[str, str]]:
        """The consumers given up as lost, for the node's /diagnostics (:func:`loss_report`)."""
        return loss_report({}, self.lost, "consumer")

    def start(self) -> str:
        """WAITING, RUNNING (from now on) or GAVE_UP (the consumers never appeared)."""
        if self.started is not None:
            return self.RUNNING
        if self.monitor.ready(self.consumers, self.publishers):
            self.started = time.monotonic()
            return self.RUNNING
        if time.monotonic() - self.created > self.start_timeout_s:
            return self.GAVE_UP
        return self.WAITING

    def end(self) -> bool | None:
        """Call after the last message, repeatedly (the first call announces the end): None
        while waiting for the consumers, True once they have all finished, False when they
        did not within ``linger_s``."""
        if self.finished_at is None:
            self.finished_at = time.monotonic()
            self.reporter.publish(finished=True)
        if self.monitor.all_finished(self.consumers):
            return True
        if time.monotonic() - self.finished_at > self.linger_s:
            return False
        return None


class ConsumerStream:
    """The stream side of a consumer node (estimator, detector, recorder): its status, the
    other nodes' statuses, and the end of its input — checked in one place for all of them.

    The end is checked every :attr:`CHECK_PERIOD_S` and as soon as a producer's first status or
    its first finished status arrives (the end goes down a chain of nodes: at a tick each it
    would take a tick per node). Once :meth:`StreamMonitor.ended` says the input is over,
    ``on_end(missing)`` is called, once: ``missing`` is ``{}`` when every announced message
    arrived, else the shortfall per topic. The node then announces its own end with
    :meth:`finish`, and reports the loss (:meth:`loss`) in its last /diagnostics status.

    Grace time: once every producer has announced its end, the missing messages of a topic
    are waited for ``end_idle_s`` at most, counted from the end of the producers short of it
    or from the topic's last message, whichever is later (a backlog still arriving is no
    loss; another topic's progress, such as the node's own /diagnostics that the recorder
    records every second, is none: it once kept the bag open for ever).

    The first status goes out from the timer too (see :class:`StreamReporter`), once the
    node spins."""

    CHECK_PERIOD_S = 0.05

    def __init__(self, node, topics: Iterable[str], *, every: int, producers: Iterable[str],
                 received: dict[str, int] | None, end_idle_s: float,
                 on_end: Callable[[dict], None], publishers: dict | None = None,
                 on_check: Callable[[], None] | None = None) -> None:
        """``received``: messages received per consumed topic (None: the reporter's counts;
        read at each check only, nothing is added per message); ``on_check``: the node's own
        periodic work, run first at each check."""
        name = node.get_name()
        self.reporter = StreamReporter(node, name, topics, every=every, publishers=publishers)
        self.monitor = StreamMonitor(node, name, on_news=self.check)
        self.producers = [p for p in producers if p]
        self.received = self.reporter.counts if received is None else received
        self.end_idle_s = end_idle_s
        self.on_end = on_end
        self.on_check = on_check
        self.finished = False
        self.lost: dict[str, float] = {}  # producers given up as lost → their silence [s]
        self.missing: dict[str, int] = {}  # announced, never arrived, per topic (at the end)
        self._loss_seen_s: float | None = None  # when a producer was first seen lost
        start = time.monotonic()
        # per topic: (messages received, monotonic time of the check that saw that number)
        self._progress = {topic: (n, start) for topic, n in self.received.items()}
        self._finished_seen: dict[str, float] = {}  # producer → when first seen finished
        node.create_timer(self.CHECK_PERIOD_S, self.check)

    def _track(self) -> None:
        """At each check: which topics made progress, which producers have finished (a few
        dict look-ups; nothing is taken per message)."""
        now = time.monotonic()
        progress = self._progress
        for topic, n in self.received.items():
            if progress.get(topic, (None,))[0] != n:
                progress[topic] = (n, now)
        for producer in self.producers:
            if producer not in self._finished_seen and self.monitor.finished(producer):
                self._finished_seen[producer] = now

    def quiet_since_s(self, missing: dict[str, int]) -> float:
        """When the ``missing`` topics last made progress (monotonic): their last message, or
        the end of a producer that announced more of them than arrived, if later."""
        since = -math.inf
        for topic in missing:
            n, at = self._progress.get(topic, (0, -math.inf))
            since = max(since, at)
            for producer in self.producers:
                if self.monitor.counts(producer).get(topic, 0) > n:
                    since = max(since, self._finished_seen.get(producer, math.inf))
        return since

    def _last_arrival_s(self) -> float:
        """The last progress on any topic a producer announced (monotonic)."""
        announced: set[str] = set()
        for producer in self.producers:
            announced.update(self.monitor.counts(producer))
        return max((at for topic, (_, at) in self._progress.items() if topic in announced),
                   default=-math.inf)

    def check(self) -> None:
        if self.on_check is not None:
            self.on_check()
        self.monitor.awake()
        if not self.finished and self.producers:
            caught_up = self.monitor.caught_up(self.producers, self.received)
            if caught_up is not None and caught_up > self.reporter.caught_up_ns:
                self.reporter.caught_up_ns = caught_up
                self.reporter.publish()
        self.reporter.heartbeat()
        if self.finished or not self.producers:
            return
        self._track()
        missing = self.monitor.ended(self.producers, self.received, self.end_idle_s,
                                     self.quiet_since_s)
        if missing is None:
            missing = self._without_lost_producers()
        if missing is not None:
            self.missing = dict(missing)
            self.on_end(missing)
            self.finish()  # the node's on_end normally did; never check again either way

    def _without_lost_producers(self) -> dict[str, int] | None:
        """End of input when a producer has gone silent (killed, hung) and nothing has
        arrived for LOST_AFTER_S: the shortfall of the rest (an error names the lost), or None
        while the stream goes on."""
        lost = self.monitor.lost(self.producers)
        if not lost or time.monotonic() - self._last_arrival_s() <= LOST_AFTER_S:
            return None
        rest = [p for p in self.producers if p not in lost]
        now = time.monotonic()
        if self._loss_seen_s is None:
            self._loss_seen_s = now
        alive = [p for p in rest if self.monitor.seen(p) and not self.monitor.finished(p)]
        if alive and now - self._loss_seen_s <= LOST_AFTER_S:
            return None  # their input is cut too: they end soon, and their last status counts
        self.lost = lost
        names = ", ".join(f"{n} ({s:.0f} s)" for n, s in lost.items())
        self.reporter.node.get_logger().error(
            f"producer(s) silent, stopped or hung: {names}; ending the input without them "
            "(what they did not send is lost)")
        return self.monitor.shortfall(rest, self.received)

    def finish(self) -> None:
        """Publish this node's finished status (once)."""
        if not self.finished:
            self.finished = True
            self.reporter.publish(finished=True)

    def loss(self) -> tuple[int, str, dict[str, str]]:
        """What the input lost, for the node's /diagnostics: (level, text, values); level 0
        and text "" when nothing was lost, WARN for missing messages, ERROR for a lost
        producer. Values: ``missing_messages`` (total), ``missing.<topic>``,
        ``lost_producers``."""
        return loss_report(self.missing, self.lost, "producer")


def loss_report(missing: dict[str, int], lost: dict[str, float], role: str
                ) -> tuple[int, str, dict[str, str]]:
    """(level, text, values) of a stream's loss: messages ``missing`` per topic, nodes
    ``lost`` (name → silence [s]) in the ``role`` of producer or consumer."""
    parts, values = [], {}
    if missing:
        total = sum(missing.values())
        parts.append(f"{total} announced message(s) never arrived ("
                     + ", ".join(f"{t} {n}" for t, n in sorted(missing.items())) + ")")
        values["missing_messages"] = str(total)
        values.update({f"missing.{t}": str(n) for t, n in sorted(missing.items())})
    if lost:
        names = ",".join(sorted(lost))
        parts.append(f"lost {role}(s): {names}")
        values[f"lost_{role}s"] = names
    level = 2 if lost else 1 if missing else 0
    return level, "; ".join(parts), values
