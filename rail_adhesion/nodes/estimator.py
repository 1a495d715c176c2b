"""Estimator node: the Kalman–Bucy creep-force estimate from the sensor topics (§7).

Each sensor topic has its own subscription; messages go through a small reorder buffer so
the filter applies them in time-stamp order (asynchronous topics, multi-rate sensors), then
through :class:`rail_adhesion.pipeline.EstimatorStage` — the same code the offline engine
runs. One CreepForceEstimate is published per sensor time stamp.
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

NODE_NAME = "estimator"
NODE_PARAMETERS = {
    "scenario": ("", "scenario YAML giving the vehicle and the track database "
                     "(\"\" = the packaged default)"),
    "reorder_window_s": (0.02, "[s] hold sensor messages this long to apply them in stamp "
                               "order (topics arrive independently)"),
    "producers": (["simulator"], "nodes whose end of stream ends this node's input"),
}


def make_node(context, overrides: dict | None = None, name: str = NODE_NAME):
    from rail_adhesion_msgs.msg import CreepForceEstimate, SuspensionDeflection, TrackPosition
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from sensor_msgs.msg import Imu

    from rail_adhesion import ros_messages as rm
    from rail_adhesion import topics
    from rail_adhesion.estimator import estimator_config_from_dict
    from rail_adhesion.pipeline import (
        BOGIE_IMU,
        DEFLECTION,
        POSITION,
        WHEELSET_IMU,
        EstimatorStage,
        ReorderBuffer,
        SensorMessage,
    )
    from rail_adhesion.scenario import load_scenario


    class EstimatorNode(Node):
        def __init__(self):
            params = [Parameter(k, value=v) for k, v in (overrides or {}).items()]
            super().__init__(name, context=context, parameter_overrides=params)
            p = declare_from_file(self, "estimator.yaml", NODE_NAME, NODE_PARAMETERS)
            node_p = {k: p.pop(k) for k in NODE_PARAMETERS}
            if not node_p["reorder_window_s"] >= 0:
                raise ValueError("parameter reorder_window_s: must be >= 0")
            config = estimator_config_from_dict({NODE_NAME: {"ros__parameters": p}},
                                                source=f"{name} parameters")
            self.scenario = load_scenario(node_p["scenario"] or None)
            self.stage = EstimatorStage(self.scenario.vehicle, self.scenario.track, config,
                                        self.scenario.sensors.rate_hz)
            self.buffer = ReorderBuffer(int(node_p["reorder_window_s"] * 1e9))
            self.producers = [x for x in node_p["producers"] if x]
            self.group: list = []
            self.publisher = self.create_publisher(
                CreepForceEstimate, topics.CREEP_FORCES.name, qos_profile("stream"))
            sensor_qos = qos_profile("sensor")
            subs = (
                (topics.POSITION.name, TrackPosition, POSITION,
                 lambda m: (m.chainage_m, m.speed_mps)),
                (topics.WHEELSET_IMU.name, Imu, WHEELSET_IMU,
                 lambda m: (m.angular_velocity.z, m.linear_acceleration.y)),
                (topics.BOGIE_IMU.name, Imu, BOGIE_IMU,
                 lambda m: (m.angular_velocity.z, m.linear_acceleration.y)),
                (topics.SUSPENSION.name, SuspensionDeflection, DEFLECTION,
                 lambda m: (m.lateral_m, m.yaw_rad)),
            )
            self.received = {}
            for topic, cls, kind, fields in subs:
                self.received[topic] = 0
                self.create_subscription(cls, topic, self._callback(topic, kind, fields),
                                         sensor_qos)
            self.reporter = StreamReporter(
                self, name, [*self.received, topics.CREEP_FORCES.name], every=100)
            self.monitor = StreamMonitor(self, name)
            self.diagnostics = Diagnostics(self, name)
            self.done = False
            self.finished = False
            self.create_timer(0.05, self._check_end)
            self.reporter.publish()

        def _callback(self, topic, kind, fields):
            def on_message(msg):
                t_ns = rm.stamp_ns(msg.header)
                a, b = fields(msg)
                self.received[topic] += 1
                self.reporter.count(topic)
                for message in self.buffer.push(SensorMessage(kind, t_ns, a, b)):
                    self._apply(message)
                self.reporter.progress()

            return on_message

        def _apply(self, message) -> None:
            if self.group and message.t_ns != self.group[0].t_ns:
                self._flush_group()
            self.group.append(message)

        def _flush_group(self) -> None:
            group, self.group = self.group, []
            out = self.stage.feed_group(group)
            t_ns = group[0].t_ns
            if out is not None:
                self.publisher.publish(rm.estimate_message(out, t_ns))
                self.reporter.count(topics.CREEP_FORCES.name, t_ns)
            else:
                self.reporter.stamp_ns = max(self.reporter.stamp_ns, t_ns)
            self.diagnostics.maybe_publish(t_ns, 0, "ok", {
                "applied": self.stage.applied, "late": self.buffer.late,
                "nis": getattr(out, "nis", float("nan"))})

        def _check_end(self) -> None:
            self.reporter.heartbeat()
            if self.finished or not self.producers:
                return
            if self.monitor.complete(self.producers, self.received):
                for message in self.buffer.flush():
                    self._apply(message)
                if self.group:
                    self._flush_group()
                self.finished = True
                self.reporter.publish(finished=True)
                self.get_logger().info(f"end of stream: received {self.received}")

        def close(self) -> None:
            if not self.finished:
                self.reporter.publish(finished=True)

    return EstimatorNode()


def main(args=None) -> int:
    return spin_node(make_node, args)


if __name__ == "__main__":
    sys.exit(main())
