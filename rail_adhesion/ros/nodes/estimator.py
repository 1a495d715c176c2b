"""Estimator node: the Kalman–Bucy creep-force estimate from the sensor topics (§7).

Each sensor topic has its own subscription; messages go through a small reorder buffer so
the filter applies them in time-stamp order (asynchronous topics, multi-rate sensors; a topic
whose producer reports what it sent is waited for rather than overtaken: docs/reliability.md
"A topic held up in transport is waited for"), then
through :class:`rail_adhesion.pipeline.stages.EstimatorStage` — the same code the offline engine
runs, with its :class:`rail_adhesion.estimation.faults.SensorGuard` (parameters
``fault_detection.*``
from config/faults.yaml). One CreepForceEstimate is published per sensor time stamp.

Faults are counted and reported on /diagnostics (WARN once any fault was seen, ERROR while a
sensor is stuck or silent, or when an output had to be withheld); a backward time jump (bag
loop) restarts the reorder buffer and the filter. Nothing non-finite is ever published: an
estimate with a NaN/inf number is withheld and counted (``nonfinite_withheld``).
"""

from __future__ import annotations

import math
import sys
import time

from rail_adhesion_msgs.msg import (
    AxleLoad,
    AxleSpeed,
    CreepForceEstimate,
    ReferenceSpeed,
    SuspensionDeflection,
    SuspensionIdentification,
    TrackEstimate,
    TrackPosition,
    TractionDemand,
)
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import Imu

from rail_adhesion.estimation.estimator import estimator_config_from_dict
from rail_adhesion.estimation.faults import SECTION, fault_config_from_dict
from rail_adhesion.io import messages as rm
from rail_adhesion.io import topics
from rail_adhesion.io.cdr import stamp_values
from rail_adhesion.io.stamps import seconds_to_ns
from rail_adhesion.pipeline.recording import track_estimate_blobs
from rail_adhesion.pipeline.stages import (
    BOGIE_IMU,
    DEFLECTION,
    DEMAND,
    LONGITUDINAL_KINDS,
    POSITION,
    REFERENCE_SPEED,
    TACHO,
    WHEELSET_IMU,
    EstimatorStage,
    ReorderBuffer,
    SensorMessage,
)
from rail_adhesion.ros.diagnostics import Diagnostics
from rail_adhesion.ros.names import relative
from rail_adhesion.ros.nonfinite import NonfiniteScreen
from rail_adhesion.ros.params import (
    END_IDLE_PARAMETER,
    declare_from_file,
    end_idle_s,
    parameter_overrides,
)
from rail_adhesion.ros.qos import qos_profile
from rail_adhesion.ros.spin import spin_node
from rail_adhesion.ros.stream import ConsumerStream
from rail_adhesion.ros.track import TRACK_PARAMETERS, node_track
from rail_adhesion.scenario.loader import load_scenario

NODE_NAME = "estimator"
NODE_PARAMETERS = {
    "scenario": ("", "scenario YAML giving the vehicle and the track database "
                     "(\"\" = the packaged default)"),
    "reorder_window_s": (0.02, "[s] hold sensor messages this long to apply them in stamp "
                               "order (topics arrive independently)"),
    "transport_hold_s": (10.0, "[s] a stamp whose missing message a producer has announced "
                               "(still on its way) is held this long at most (wall time), "
                               "then the reorder window releases it"),
    "producers": (["simulator"], "nodes whose end of stream ends this node's input"),
    "end_idle_s": END_IDLE_PARAMETER,
    **TRACK_PARAMETERS,
}

ALL_KINDS = frozenset((POSITION, WHEELSET_IMU, BOGIE_IMU, DEFLECTION))
#: the sensor subscriptions: topic, message type, stage kind
SENSORS = ((topics.POSITION.name, TrackPosition, POSITION),
           (topics.WHEELSET_IMU.name, Imu, WHEELSET_IMU),
           (topics.BOGIE_IMU.name, Imu, BOGIE_IMU),
           (topics.SUSPENSION.name, SuspensionDeflection, DEFLECTION))
#: with a speed profile: the longitudinal sensors (physics.md §4.6)
LONGITUDINAL_SENSORS = ((topics.AXLE_SPEED.name, AxleSpeed, TACHO),
                        (topics.REFERENCE_SPEED.name, ReferenceSpeed, REFERENCE_SPEED),
                        (topics.TRACTION_DEMAND.name, TractionDemand, DEMAND))


class EstimatorNode(Node):
    """The estimator stage between the sensor topics and /adhesion/creep_forces (parameters:
    config/estimator.yaml, config/faults.yaml and :data:`NODE_PARAMETERS`)."""

    def __init__(self, context=None, overrides: dict | None = None, name: str = NODE_NAME):
        super().__init__(name, context=context,
                         parameter_overrides=parameter_overrides(overrides))
        node_p, config, faults = self._declare_parameters()
        self.scenario = load_scenario(node_p["scenario"] or None)
        track, on_board = node_track(node_p, self.scenario)
        self.stage = EstimatorStage(self.scenario.vehicle, track, config,
                                    self.scenario.sensors.rate_hz, faults=faults)
        self.stage.prepare(self.scenario.speed_mps)  # the first samples' set-up, now
        # a stamp goes to the filter as soon as its four messages are in (no added latency);
        # with a speed profile its seven (the in-order shortcut is for the four alone)
        self._longitudinal = bool(self.scenario.varying_speed)
        self.kinds = ALL_KINDS | (frozenset(LONGITUDINAL_KINDS) if self._longitudinal
                                  else frozenset())
        self.buffer = ReorderBuffer(int(node_p["reorder_window_s"] * 1e9),
                                    complete_kinds=self.kinds)
        self._jump_ns = int(faults.time_jump_s * 1e9) if faults.enabled else None
        self.late = 0  # late messages of earlier buffers (before a time-jump restart)
        self.withheld = 0
        self.group: list = []
        # the usual arrival: one stamp's four topics in canonical order, nothing held —
        # its readings are collected here and go to the stage at once (feed_stamp)
        self._stamp: list = []
        self._stamp_ns = 0
        self._arrival = time.monotonic()
        self.publisher = self.create_publisher(
            CreepForceEstimate, relative(topics.CREEP_FORCES.name), qos_profile("stream"))
        # /estimator/identification: one message per closed averaging block (§7.12), as the
        # offline recorder writes them
        self.identification_publisher = self.create_publisher(
            SuspensionIdentification, relative(topics.IDENTIFICATION.name),
            qos_profile("stream"))
        publishers = {topics.CREEP_FORCES.name: self.publisher,
                      topics.IDENTIFICATION.name: self.identification_publisher}
        # /track/estimate (a track not the database as stored): each message once the
        # stream has reached its stamp, the offline recorder's messages
        self._track_messages = None
        if on_board is not None:
            self._track_messages = list(zip(*track_estimate_blobs(on_board), strict=True))
            self._track_messages.reverse()  # popped from the end, oldest first
            self._track_publisher = publishers[topics.TRACK_ESTIMATE.name] = \
                self.create_publisher(TrackEstimate, relative(topics.TRACK_ESTIMATE.name),
                                      qos_profile("stream"))
        self._transport_hold_s = node_p["transport_hold_s"]
        self._held_since: float | None = None  # wall time the buffer's oldest stamp is held from
        self._subscribe_sensors()
        self._estimate_codecs: dict = {}  # last_sensor → MessageCodec
        self._screen = NonfiniteScreen(rm.ESTIMATE_FIELDS[2:], rm.ESTIMATE_SIZES)
        self.end_idle_s = end_idle_s(node_p["end_idle_s"])
        self.stream = ConsumerStream(
            self, [*self.received, *publishers], every=250, publishers=publishers,
            producers=node_p["producers"], received=self.received, end_idle_s=self.end_idle_s,
            on_end=self._end_of_stream, on_check=self._release_confirmed)
        self.reporter, self.monitor = self.stream.reporter, self.stream.monitor
        self.diagnostics = Diagnostics(self, name)
        self._last_level = 0
        self.done = False

    def _subscribe_sensors(self) -> None:
        """One subscription per sensor topic (raw: the two readings,
        ros_messages.READING_FIELDS, are read from the CDR; a message of another layout,
        another frame id, is deserialised instead) and the load-weigh signal's."""
        sensor_qos = qos_profile("sensor")
        self.received = {}
        self._topic_kinds: dict[str, int] = {}
        for topic, cls, kind in (*SENSORS, *(LONGITUDINAL_SENSORS if self._longitudinal
                                             else ())):
            self.received[topic] = 0
            self._topic_kinds[topic] = kind
            self.create_subscription(
                cls, relative(topic), self._callback(topic, kind, cls, rm.reading_codec(topic)),
                sensor_qos, raw=True)
        self.received[topics.AXLE_LOAD.name] = 0
        self.load_ignored = 0  # load-weigh readings that came after the first sensor reading
        self.create_subscription(AxleLoad, relative(topics.AXLE_LOAD.name), self._on_axle_load,
                                 sensor_qos)

    def _declare_parameters(self) -> tuple:
        """(this node's own parameters, the estimator's configuration, the fault guard's)."""
        name = self.get_name()
        p = declare_from_file(self, "estimator.yaml", NODE_NAME, NODE_PARAMETERS)
        node_p = {k: p.pop(k) for k in NODE_PARAMETERS}
        for key in ("reorder_window_s", "transport_hold_s"):
            value = node_p[key]
            if not (math.isfinite(value) and 0 <= value <= 10.0):
                raise ValueError(f"parameter {key}: must be within [0, 10] s (got {value})")
        fd = declare_from_file(self, "faults.yaml", NODE_NAME)[SECTION]
        faults = fault_config_from_dict(fd, source=f"{name} parameters")
        config = estimator_config_from_dict({NODE_NAME: {"ros__parameters": p}},
                                            source=f"{name} parameters")
        return node_p, config, faults

    @property
    def finished(self) -> bool:
        """This node has announced the end of its output."""
        return self.stream.finished

    def _callback(self, topic, kind, cls, codec):
        def on_message(data):
            self._arrival = time.monotonic()
            values = codec.decode(data)
            if values is None:
                values = codec.values_of(deserialize_message(data, cls))
            sec, nanosec, a, b = values
            t_ns = sec * 1_000_000_000 + nanosec
            self.received[topic] += 1
            self.reporter.count(topic)
            buffer = self.buffer
            if (self._jump_ns is not None
                    and t_ns < buffer.released_until - self._jump_ns):
                # backward time jump (bag loop): apply what the old timeline left, then
                # take the new one from its start (the stage resets the filter)
                self._spill_stamp()
                self.late += buffer.late
                for message in buffer.restart():
                    self._apply(message)
                if self.group:
                    self._flush_group()
                buffer.late = 0
            stamp = self._stamp
            if (kind == len(stamp) and not self.group and not len(buffer)
                    and not self._longitudinal
                    and (t_ns == self._stamp_ns if kind else t_ns > buffer.released_until)):
                # in order: what the reorder buffer would release is this stamp, whole
                self._stamp_ns = t_ns
                stamp.append((a, b))
                if kind == DEFLECTION:
                    self._stamp = []
                    buffer.released_until = t_ns
                    self._emit(t_ns, self.stage.feed_stamp(t_ns, stamp))
            else:
                self._spill_stamp()
                for message in buffer.push(SensorMessage(kind, t_ns, a, b)):
                    self._apply(message)
            self.reporter.progress()

        return on_message

    def _on_axle_load(self, msg) -> None:
        """The load-weigh signal (§7.10): used by the model from the filter's start."""
        self._arrival = time.monotonic()
        self.received[topics.AXLE_LOAD.name] += 1
        self.reporter.count(topics.AXLE_LOAD.name, rm.stamp_ns(msg.header))
        # with its variance: the identified stiffness's 1σ includes it (§7.12), as offline
        if (not self.stage.set_axle_load(msg.load_n, msg.variance)
                and self.stage.axle_load_n is None):
            self.load_ignored += 1

    def _spill_stamp(self) -> None:
        """The in-order stamp collected so far into the reorder buffer (it arrived before
        anything the buffer will get next)."""
        stamp, self._stamp = self._stamp, []
        for kind, (a, b) in enumerate(stamp):
            for message in self.buffer.push(SensorMessage(kind, self._stamp_ns, a, b)):
                self._apply(message)

    def _release_confirmed(self) -> None:
        """While stamps are held (at each stream check): what the producers' statuses say has
        nothing more on its way goes out (:meth:`ReorderBuffer.confirm`) — a topic held up in
        transport is waited for, a silent one is not; held past ``transport_hold_s``, the
        reorder window decides."""
        buffer = self.buffer
        word = self._producers_word()
        released = buffer.confirm(word) if word else []  # from the first status on
        if not len(buffer):
            self._held_since = None
            for message in released:
                self._apply(message)
            return
        now = time.monotonic()
        if self._held_since is None or released:
            self._held_since = now
        elif now - self._held_since > self._transport_hold_s:
            released = buffer.release_by_window()
            self.get_logger().warning(
                f"sensor messages announced but not arrived within {self._transport_hold_s:g} s: "
                f"{len(released)} held message(s) released by the reorder window")
            self._held_since = now
        for message in released:
            self._apply(message)

    def _producers_word(self) -> dict[int, int | None]:
        """Per sensor kind a producer reports: the stamp up to which all it announced has
        arrived (its status's stamp less 1 ns: that stamp may be part-published), or None
        while some is still on its way."""
        word: dict[int, int | None] = {}
        for producer in self.stream.producers:
            counts = self.monitor.counts(producer)
            final_ns = self.monitor.stamp_ns(producer) - 1
            for topic, kind in self._topic_kinds.items():
                if topic in counts:
                    word[kind] = final_ns if self.received[topic] >= counts[topic] else None
        return word

    def _apply(self, message) -> None:
        if self.group and message.t_ns != self.group[0].t_ns:
            self._flush_group()
        self.group.append(message)
        if len(self.group) == len(self.kinds) and {m.kind for m in self.group} == self.kinds:
            self._flush_group()  # complete: publish now rather than at the next stamp

    def _flush_group(self) -> None:
        group, self.group = self.group, []
        self._emit(group[0].t_ns, self.stage.feed_group(group))

    def _emit(self, t_ns: int, out) -> None:
        """Publish the estimate of stamp ``t_ns`` (None: nothing to publish)."""
        guard = self.stage.guard
        msg = None
        if out is not None:
            numbers = rm.estimate_numbers(out, healthy=guard.healthy())
            bad = self._screen(numbers)
            if bad:  # never publish a non-finite number (final guard)
                self.withheld += 1
                self.get_logger().error(f"estimate at {t_ns} ns withheld: non-finite {bad}")
            else:
                codec = self._estimate_codecs.get(out.sensor)
                if codec is None:
                    codec = self._estimate_codecs[out.sensor] = rm.estimate_codec(out.sensor)
                msg = codec.encode_flat(*stamp_values(t_ns), *numbers)
        if msg is not None:
            self.publisher.publish(msg)
            self.reporter.count(topics.CREEP_FORCES.name, t_ns)
        else:
            self.reporter.stamp_ns = max(self.reporter.stamp_ns, t_ns)
        ident = self.stage.identification
        if ident is not None and ident.identifier.history:  # a block closed at this stamp
            self._publish_identification(ident.drain())
        if self._track_messages:
            self._publish_track(t_ns)
        # delay: from the arrival of the stamp's last message to the estimate's publication
        self.diagnostics.tick(time.monotonic() - self._arrival)
        self._diagnose(t_ns, out)

    def _publish_identification(self, snapshots) -> None:
        """/estimator/identification: one message per (stamp [s], identification, in use)
        snapshot, stamped as the offline recorder stamps them."""
        for t_s, identification, in_use in snapshots:
            t_ns = seconds_to_ns(t_s)
            self.identification_publisher.publish(
                rm.identification_message(t_ns, identification, in_use))
            self.reporter.count(topics.IDENTIFICATION.name, t_ns)

    def _publish_track(self, t_ns: int) -> None:
        """The /track/estimate messages stamped up to ``t_ns``."""
        pending = self._track_messages
        reporter = self.reporter
        while pending and pending[-1][0] <= t_ns:
            stamp_ns, blob = pending.pop()
            self._track_publisher.publish(blob)
            reporter.count(topics.TRACK_ESTIMATE.name, stamp_ns)

    def health(self, out=None) -> tuple[int, str, dict]:
        """(level, message, values) of this node's DiagnosticStatus."""
        stage, guard = self.stage, self.stage.guard
        level = guard.level()
        if self.withheld or stage.nonfinite_outputs or stage.errors:
            level = 2
        problems = []
        if guard.stuck_topics():
            problems.append(f"stuck: {','.join(guard.stuck_topics())}")
        if guard.silent_topics():
            problems.append(f"silent: {','.join(guard.silent_topics())}")
        if stage.restarts:
            problems.append(f"{stage.restarts} filter restart(s)")
        if self.withheld or stage.nonfinite_outputs:
            problems.append(f"{self.withheld + stage.nonfinite_outputs} non-finite "
                            "estimate(s) withheld")
        if guard.total:
            problems.append(f"{guard.total} sensor fault(s), last {guard.last_fault}")
        loss_level, loss, loss_values = self.stream.loss()  # the input's end, if short
        if loss:
            level = max(level, loss_level)
            problems.append(loss)
        message = "; ".join(problems) if problems else "ok"
        values = {**loss_values, "applied": stage.applied, "rejected": stage.rejected,
                  "late": self.late + self.buffer.late, "restarts": stage.restarts,
                  "load_weigh_late": self.load_ignored,
                  "nonfinite_withheld": self.withheld + stage.nonfinite_outputs,
                  "filter_errors": stage.errors, "last_filter_error": stage.last_error,
                  "nis": getattr(out, "nis", 0.0), **guard.summary()}
        return level, message, values

    def _diagnose(self, t_ns: int, out=None, force: bool = False) -> None:
        # the cheap level every stamp; the full status only when it is to be published
        guard = self.stage.guard
        level = 2 if (self.withheld or self.stage.nonfinite_outputs or self.stage.errors
                      ) else guard.level()
        if force or level != self._last_level or self.diagnostics.due():
            level, message, values = self.health(out)
            self.diagnostics.publish(t_ns, level, message, values)
        self._last_level = level

    def _end_of_stream(self, missing: dict) -> None:
        """The producers' stream is over: apply what is held, publish the last estimates,
        announce the end."""
        self._spill_stamp()
        for message in self.buffer.flush():
            self._apply(message)
        if self.group:
            self._flush_group()
        if self._track_messages:  # cells reached after the last published stamp
            self._publish_track(2**63 - 1)
        # the last status before the end: a recorder closes its bag once it has the end
        self._diagnose(self.reporter.stamp_ns, force=True)
        self.stream.finish()
        if missing:
            self.get_logger().warning(
                f"end of stream with sensor messages missing (announced but not received "
                f"within {self.end_idle_s:g} s of the producers' end): {missing}; "
                f"received {self.received}")
        else:
            self.get_logger().info(f"end of stream: received {self.received}")

    def close(self) -> None:
        self.stream.finish()


def main(args=None) -> int:
    return spin_node(EstimatorNode, args)


if __name__ == "__main__":
    sys.exit(main())
