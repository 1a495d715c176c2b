"""Replay node: publishes a recorded bag's sensor topics with their original timing."""

from __future__ import annotations

import sys

from rail_adhesion.nodes._common import spin_node

NODE_NAME = "replay"


def make_node(context):
    from rclpy.node import Node
    from rosgraph_msgs.msg import Clock

    class ReplayNode(Node):
        def __init__(self):
            super().__init__(NODE_NAME, context=context)
            self.declare_parameter("bag", "")
            self.declare_parameter("rate", 1.0)
            self.clock = self.create_publisher(Clock, "/clock", 10)

    return ReplayNode()


def main(args=None) -> int:
    return spin_node(make_node, args)


if __name__ == "__main__":
    sys.exit(main())
