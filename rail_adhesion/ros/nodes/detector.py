"""Detector node: adhesion level per distance window and low-adhesion events (§8).

Converts each CreepForceEstimate and calls :class:`rail_adhesion.pipeline.stages.DetectorStage` (the
offline engine's code path); publishes /adhesion/state per window and /adhesion/events on open,
update and close. The chainage they report is the train's position (docs/estimator.md §7.14):
the node reads /train/position (odometry and fix), and an output waits until the readings up
to its stamp are in. Events are RELIABLE + TRANSIENT_LOCAL: a late subscriber still gets them.

Nothing non-finite is published: an input estimate with a non-finite force or chainage is
dropped before the detector (``nonfinite_inputs``), and an output whose numbers are NaN/inf
(other than the fields documented as NaN: unfitted slope ratios, positions without a geographic
origin) is withheld (``nonfinite_withheld``); both are counted on /diagnostics (ERROR).
"""

from __future__ import annotations

import math
import sys
import time

from rail_adhesion_msgs.msg import (
    AdhesionEvent,
    AdhesionState,
    AxleLoad,
    CreepForceEstimate,
    TrackPosition,
)
from rclpy.node import Node
from rclpy.serialization import deserialize_message

from rail_adhesion.detection.detector import (
    EVENT_CLOSED,
    EVENT_OPEN,
    EVENT_UPDATE,
    detector_config_from_dict,
)
from rail_adhesion.detection.detector import AdhesionEvent as CoreEvent
from rail_adhesion.io import messages as rm
from rail_adhesion.io import topics
from rail_adhesion.pipeline.positioning import train_position
from rail_adhesion.pipeline.stages import DetectorStage
from rail_adhesion.ros.diagnostics import Diagnostics
from rail_adhesion.ros.names import relative
from rail_adhesion.ros.nonfinite import nonfinite_fields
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
from rail_adhesion.ros.track import TRACK_PARAMETERS, node_track
from rail_adhesion.scenario.loader import load_scenario

NODE_NAME = "detector"
NODE_PARAMETERS = {
    "scenario": ("", "scenario YAML giving the vehicle and the track database "
                     "(\"\" = the packaged default)"),
    "producers": (["estimator"], "nodes whose end of stream ends this node's input"),
    "position_hold_s": (10.0, "[s] an output waits this long at most (wall time) for the "
                              "/train/position reading of its stamp, then is placed on the "
                              "position as it stands (the odometry carried on from the last "
                              "fix), counted on /diagnostics"),
    "end_idle_s": END_IDLE_PARAMETER,
    "niceness": NICENESS_PARAMETER,
    **TRACK_PARAMETERS,  # the estimator's track, read the same way
}

_STATUS_NAMES = {EVENT_OPEN: "opened", EVENT_UPDATE: "updated", EVENT_CLOSED: "closed"}


class DetectorNode(Node):
    """The detector stage between /adhesion/creep_forces and /adhesion/state, /adhesion/events
    (parameters: config/detector.yaml and :data:`NODE_PARAMETERS`)."""

    def __init__(self, context=None, overrides: dict | None = None, name: str = NODE_NAME):
        super().__init__(name, context=context,
                         parameter_overrides=parameter_overrides(overrides))
        p = declare_from_file(self, "detector.yaml", NODE_NAME, NODE_PARAMETERS)
        node_p = {k: p.pop(k) for k in NODE_PARAMETERS}
        config = detector_config_from_dict({NODE_NAME: {"ros__parameters": p}},
                                           source=f"{name} parameters")
        self.scenario = load_scenario(node_p["scenario"] or None)
        # the outputs' chainage is the train's position from /train/position (§7.14)
        position = train_position(self.scenario.database_track, node_p["track_source"])
        self.stage = DetectorStage(self.scenario.vehicle, node_track(node_p, self.scenario)[0],
                                   config, position)
        self.end_idle_s = end_idle_s(node_p["end_idle_s"])
        self.states = self.create_publisher(AdhesionState, relative(topics.ADHESION_STATE.name),
                                            qos_profile("stream"))
        self.events = self.create_publisher(AdhesionEvent, relative(topics.ADHESION_EVENTS.name),
                                            qos_profile("events"))
        # /train/position counted too: the producers then wait for this node's subscription,
        # and its input ends once it has every reading the estimator had
        self.received = {topics.CREEP_FORCES.name: 0, topics.POSITION.name: 0}
        # raw: the inputs are read from the CDR (cdr.MessageCodec), else deserialised
        self._codec = rm.estimate_input_codec()
        self.create_subscription(CreepForceEstimate, relative(topics.CREEP_FORCES.name),
                                 self._on_estimate, qos_profile("stream"), raw=True)
        # the odometry and the fix of each stamp (§7.14)
        self._fix_codec = rm.fix_codec()
        self.create_subscription(TrackPosition, relative(topics.POSITION.name),
                                 self._on_position, qos_profile("sensor"), raw=True)
        # the load-weigh signal (§7.10), not counted: it comes from the sensors' producer
        self.create_subscription(AxleLoad, relative(topics.AXLE_LOAD.name),
                                 lambda msg: self.stage.set_axle_load(msg.load_n),
                                 qos_profile("sensor"))
        self.stream = ConsumerStream(
            self, [topics.CREEP_FORCES.name, topics.POSITION.name, topics.ADHESION_STATE.name,
                   topics.ADHESION_EVENTS.name], every=100,
            publishers={topics.ADHESION_STATE.name: self.states,
                        topics.ADHESION_EVENTS.name: self.events},
            producers=node_p["producers"], received=self.received, end_idle_s=self.end_idle_s,
            on_end=self._end_of_stream, on_check=self._release_overdue)
        self.reporter, self.monitor = self.stream.reporter, self.stream.monitor
        self.diagnostics = Diagnostics(self, name)
        self.open_events = 0
        self.nonfinite_inputs = 0
        self.withheld = 0
        self._position_hold_s = float(node_p["position_hold_s"])
        if not self._position_hold_s > 0.0:
            raise ValueError(f"parameter position_hold_s: must be > 0 s (got "
                             f"{self._position_hold_s})")
        self._held_since = time.monotonic()  # outputs held, no position reading since then
        self._readings_seen = 0

    @property
    def finished(self) -> bool:
        """This node has announced the end of its output."""
        return self.stream.finished

    def _on_estimate(self, data) -> None:
        arrival = time.monotonic()
        self.received[topics.CREEP_FORCES.name] += 1
        values = self._codec.decode(data)
        if values is None:
            values = self._codec.values_of(deserialize_message(data, CreepForceEstimate))
        t_ns = values[0] * 1_000_000_000 + values[1]
        self.reporter.count(topics.CREEP_FORCES.name, t_ns)
        t_s, x, f, m, s_y, s_x, cov, ll, nis, lon, valid = rm.estimate_inputs(values)
        if not all(math.isfinite(v) for v in (x, f, m, *cov[0], *cov[1])):
            self.nonfinite_inputs += 1  # an upstream fault: keep it out of the windows
            self._publish([], t_ns)
        else:
            self._publish(self.stage.feed(t_s, x, f, m, s_y, s_x, cov, ll, nis, lon, valid),
                          t_ns)
        self.diagnostics.tick(time.monotonic() - arrival)
        self.reporter.progress()

    def _on_position(self, data) -> None:
        values = self._fix_codec.decode(data)
        if values is None:  # another layout: through rclpy
            values = self._fix_codec.values_of(deserialize_message(data, TrackPosition))
        t_ns = values[0] * 1_000_000_000 + values[1]
        self.received[topics.POSITION.name] += 1
        self.reporter.count(topics.POSITION.name)  # no stamp: the estimates' is this node's
        outputs = self.stage.add_position(t_ns, *values[2:5])
        if outputs:
            self._publish(outputs, t_ns)

    def _release_overdue(self) -> None:
        """At each stream check: outputs held for the /train/position reading of their stamp,
        while no reading has come for ``position_hold_s``, go out on the position as it stands
        (a position topic that has stopped must not silence the detector)."""
        held = self.stage.outputs
        readings = self.received[topics.POSITION.name]
        now = time.monotonic()
        if held is None or not len(held) or readings != self._readings_seen:
            self._held_since = now
        elif now - self._held_since > self._position_hold_s:
            outputs = held.release_unplaced()
            self.get_logger().warning(
                f"no /train/position reading for {self._position_hold_s:g} s: {len(outputs)} "
                "output(s) placed on the position as it stands")
            self._publish(outputs, self.reporter.stamp_ns)
        self._readings_seen = readings

    def _publish(self, outputs, t_ns: int) -> None:
        for out in outputs:
            msg = self._message(out)
            if msg is None:
                continue
            if isinstance(out, CoreEvent):
                self.events.publish(msg)
                self.reporter.count(topics.ADHESION_EVENTS.name)
                # opened and closed at info, each update (every bin) at debug: rclpy's
                # logger looks its caller up in the source (≈ 1 ms a line, ≈ 15 ms the first)
                log = (self.get_logger().debug if out.status == EVENT_UPDATE
                       else self.get_logger().info)
                log(f"event {out.event_id} {_STATUS_NAMES[out.status]} condition "
                    f"{out.condition} {out.start_chainage_m:.0f}-{out.end_chainage_m:.0f} m")
            else:
                self.states.publish(msg)
                self.reporter.count(topics.ADHESION_STATE.name)
        if self.diagnostics.due():
            self._diagnose(t_ns)

    def _diagnose(self, t_ns: int) -> None:
        bad = self.nonfinite_inputs + self.withheld
        level = 2 if bad else 0
        problems = [f"{self.nonfinite_inputs} non-finite estimate(s) dropped, {self.withheld} "
                    "non-finite output(s) withheld"] if bad else []
        unplaced = self.stage.outputs.unplaced if self.stage.outputs is not None else 0
        if unplaced:
            level = max(level, 1)
            problems.append(f"{unplaced} output(s) placed without the /train/position reading "
                            "of their stamp")
        loss_level, loss, loss_values = self.stream.loss()  # the input's end, if short
        if loss:
            level = max(level, loss_level)
            problems.append(loss)
        self.diagnostics.publish(t_ns, level, "; ".join(problems) or "ok", {
            "estimates": self.stage.received,
            "rejected": self.stage.detector.rejected_samples,
            "nonfinite_inputs": self.nonfinite_inputs,
            "nonfinite_withheld": self.withheld, "outputs_unplaced": unplaced, **loss_values})

    def _message(self, out):
        """The ROS message of a detector output, or None (withheld, counted) if it holds a
        non-finite number that its definition does not allow."""
        try:
            msg = (rm.adhesion_event_message(out) if isinstance(out, CoreEvent)
                   else rm.adhesion_state_message(out))
        except (ValueError, OverflowError):  # e.g. a NaN stamp
            msg, bad = None, ["header.stamp"]
        else:
            bad = nonfinite_fields(msg)
        if bad:
            self.withheld += 1
            self.get_logger().error(f"{type(out).__name__} withheld: non-finite {bad}")
            return None
        return msg

    def _end_of_stream(self, missing: dict) -> None:
        if missing:
            self.get_logger().warning(
                f"end of stream with estimates missing (announced but not received within "
                f"{self.end_idle_s:g} s of the producers' end): {missing}")
        self._end()

    def _end(self) -> None:
        """The detector's last outputs (open windows, open events), then the end announced."""
        self._publish(self.stage.finish(), self.reporter.stamp_ns)
        self._diagnose(self.reporter.stamp_ns)  # the last status (the loss, if any), then
        self.stream.finish()  # the end: a recorder closes its bag once it has the end

    def close(self) -> None:
        if not self.finished:
            self._end()


def main(args=None) -> int:
    return spin_node(DetectorNode, args)


if __name__ == "__main__":
    sys.exit(main())
