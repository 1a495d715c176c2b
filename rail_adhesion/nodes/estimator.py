"""Estimator node: Kalman-Bucy creep-force estimate from the sensor topics."""

from __future__ import annotations

import sys

from rail_adhesion.nodes._common import spin_node

NODE_NAME = "estimator"


def make_node(context):
    from diagnostic_msgs.msg import DiagnosticArray
    from rail_adhesion_msgs.msg import CreepForceEstimate, SuspensionDeflection, TrackPosition
    from rclpy.node import Node
    from rclpy.qos import qos_profile_sensor_data
    from sensor_msgs.msg import Imu

    class EstimatorNode(Node):
        def __init__(self):
            super().__init__(NODE_NAME, context=context)
            self.estimate = self.create_publisher(CreepForceEstimate, "/adhesion/creep_forces", 10)
            self.diagnostics = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
            self.counts = {"wheelset_imu": 0, "bogie_imu": 0, "deflection": 0, "position": 0}
            qos = qos_profile_sensor_data
            self.create_subscription(Imu, "/wheelset/imu", self._count("wheelset_imu"), qos)
            self.create_subscription(Imu, "/bogie/imu", self._count("bogie_imu"), qos)
            self.create_subscription(
                SuspensionDeflection, "/suspension/deflection", self._count("deflection"), qos
            )
            self.create_subscription(TrackPosition, "/train/position", self._count("position"), 10)

        def _count(self, name):
            def callback(msg):
                self.counts[name] += 1

            return callback

    return EstimatorNode()


def main(args=None) -> int:
    return spin_node(make_node, args)


if __name__ == "__main__":
    sys.exit(main())
