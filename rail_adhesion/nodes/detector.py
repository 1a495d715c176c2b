"""Detector node: adhesion level and low-adhesion events from the creep-force estimates."""

from __future__ import annotations

import sys

from rail_adhesion.nodes._common import spin_node

NODE_NAME = "detector"


def make_node(context):
    from diagnostic_msgs.msg import DiagnosticArray
    from rail_adhesion_msgs.msg import AdhesionEvent, AdhesionState, CreepForceEstimate
    from rclpy.node import Node
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    class DetectorNode(Node):
        def __init__(self):
            super().__init__(NODE_NAME, context=context)
            events_qos = QoSProfile(
                depth=100,
                reliability=ReliabilityPolicy.RELIABLE,
                durability=DurabilityPolicy.TRANSIENT_LOCAL,
            )
            self.state = self.create_publisher(AdhesionState, "/adhesion/state", 10)
            self.events = self.create_publisher(AdhesionEvent, "/adhesion/events", events_qos)
            self.diagnostics = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
            self.received = 0
            self.create_subscription(
                CreepForceEstimate, "/adhesion/creep_forces", self._on_estimate, 10
            )

        def _on_estimate(self, msg):
            self.received += 1

    return DetectorNode()


def main(args=None) -> int:
    return spin_node(make_node, args)


if __name__ == "__main__":
    sys.exit(main())
