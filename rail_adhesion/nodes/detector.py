"""Detector node: adhesion level per distance window and low-adhesion events (§8).

Converts each CreepForceEstimate and calls :class:`rail_adhesion.pipeline.DetectorStage` (the
offline engine's code path); publishes /adhesion/state per window and /adhesion/events on open,
update and close. Events are RELIABLE + TRANSIENT_LOCAL: a late subscriber still gets them.
"""

from __future__ import annotations

import sys

from rail_adhesion.nodes._common import (
    Diagnostics,
    StreamMonitor,
    StreamReporter,
    declare_from_file,
    qos_profile,
    spin_node,
)

NODE_NAME = "detector"
NODE_PARAMETERS = {
    "scenario": ("", "scenario YAML giving the vehicle and the track database "
                     "(\"\" = the packaged default)"),
    "producers": (["estimator"], "nodes whose end of stream ends this node's input"),
}


def make_node(context, overrides: dict | None = None, name: str = NODE_NAME):
    from rail_adhesion_msgs.msg import AdhesionEvent, AdhesionState, CreepForceEstimate
    from rclpy.node import Node
    from rclpy.parameter import Parameter

    from rail_adhesion import ros_messages as rm
    from rail_adhesion import topics
    from rail_adhesion.detector import AdhesionEvent as CoreEvent
    from rail_adhesion.detector import detector_config_from_dict
    from rail_adhesion.pipeline import DetectorStage
    from rail_adhesion.scenario import load_scenario


    class DetectorNode(Node):
        def __init__(self):
            params = [Parameter(k, value=v) for k, v in (overrides or {}).items()]
            super().__init__(name, context=context, parameter_overrides=params)
            p = declare_from_file(self, "detector.yaml", NODE_NAME, NODE_PARAMETERS)
            node_p = {k: p.pop(k) for k in NODE_PARAMETERS}
            config = detector_config_from_dict({NODE_NAME: {"ros__parameters": p}},
                                               source=f"{name} parameters")
            self.scenario = load_scenario(node_p["scenario"] or None)
            self.stage = DetectorStage(self.scenario.vehicle, self.scenario.track, config)
            self.producers = [x for x in node_p["producers"] if x]
            self.states = self.create_publisher(AdhesionState, topics.ADHESION_STATE.name,
                                                qos_profile("stream"))
            self.events = self.create_publisher(AdhesionEvent, topics.ADHESION_EVENTS.name,
                                                qos_profile("events"))
            self.received = {topics.CREEP_FORCES.name: 0}
            self.create_subscription(CreepForceEstimate, topics.CREEP_FORCES.name,
                                     self._on_estimate, qos_profile("stream"))
            self.reporter = StreamReporter(
                self, name, [topics.CREEP_FORCES.name, topics.ADHESION_STATE.name,
                             topics.ADHESION_EVENTS.name], every=100)
            self.monitor = StreamMonitor(self, name)
            self.diagnostics = Diagnostics(self, name)
            self.finished = False
            self.open_events = 0
            self.create_timer(0.05, self._check_end)
            self.reporter.publish()

        def _on_estimate(self, msg) -> None:
            self.received[topics.CREEP_FORCES.name] += 1
            t_ns = rm.stamp_ns(msg.header)
            self.reporter.count(topics.CREEP_FORCES.name, t_ns)
            t_s, x, f, m, s_y, s_x, cov = rm.estimate_fields(msg)
            self._publish(self.stage.feed(t_s, x, f, m, s_y, s_x, cov), t_ns)
            self.reporter.progress()

        def _publish(self, outputs, t_ns: int) -> None:
            for out in outputs:
                if isinstance(out, CoreEvent):
                    self.events.publish(rm.adhesion_event_message(out))
                    self.reporter.count(topics.ADHESION_EVENTS.name)
                    self.get_logger().info(
                        f"event {out.event_id} status {out.status} condition {out.condition} "
                        f"{out.start_chainage_m:.0f}-{out.end_chainage_m:.0f} m")
                else:
                    self.states.publish(rm.adhesion_state_message(out))
                    self.reporter.count(topics.ADHESION_STATE.name)
            self.diagnostics.maybe_publish(t_ns, 0, "ok", {
                "estimates": self.stage.received,
                "rejected": self.stage.detector.rejected_samples})

        def _check_end(self) -> None:
            self.reporter.heartbeat()
            if self.finished or not self.producers:
                return
            if self.monitor.complete(self.producers, self.received):
                self._end()

        def _end(self) -> None:
            self._publish(self.stage.finish(), self.reporter.stamp_ns)
            self.finished = True
            self.reporter.publish(finished=True)

        def close(self) -> None:
            if not self.finished:
                self._end()

    return DetectorNode()


def main(args=None) -> int:
    return spin_node(make_node, args)


if __name__ == "__main__":
    sys.exit(main())
