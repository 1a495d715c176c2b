"""Simulator node: publishes the wheelset and suspended-mass sensors, position and ground truth."""

from __future__ import annotations

import sys

from rail_adhesion.nodes._common import spin_node

NODE_NAME = "simulator"


def make_node(context):
    from diagnostic_msgs.msg import DiagnosticArray
    from rail_adhesion_msgs.msg import GroundTruth, SuspensionDeflection, TrackPosition
    from rclpy.node import Node
    from rclpy.qos import qos_profile_sensor_data
    from sensor_msgs.msg import Imu

    class SimulatorNode(Node):
        def __init__(self):
            super().__init__(NODE_NAME, context=context)
            self.declare_parameter("scenario", "")
            self.wheelset_imu = self.create_publisher(Imu, "/wheelset/imu", qos_profile_sensor_data)
            self.bogie_imu = self.create_publisher(Imu, "/bogie/imu", qos_profile_sensor_data)
            self.deflection = self.create_publisher(
                SuspensionDeflection, "/suspension/deflection", qos_profile_sensor_data
            )
            self.position = self.create_publisher(TrackPosition, "/train/position", 10)
            self.truth = self.create_publisher(GroundTruth, "/sim/ground_truth", 10)
            self.diagnostics = self.create_publisher(DiagnosticArray, "/diagnostics", 10)

    return SimulatorNode()


def main(args=None) -> int:
    return spin_node(make_node, args)


if __name__ == "__main__":
    sys.exit(main())
