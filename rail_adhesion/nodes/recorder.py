"""Recorder node: writes the pipeline's topics to an MCAP rosbag2 directory."""

from __future__ import annotations

import sys

from rail_adhesion.nodes._common import spin_node

NODE_NAME = "recorder"


def make_node(context):
    from rclpy.node import Node

    class RecorderNode(Node):
        def __init__(self):
            super().__init__(NODE_NAME, context=context)
            self.declare_parameter("output", "")

    return RecorderNode()


def main(args=None) -> int:
    return spin_node(make_node, args)


if __name__ == "__main__":
    sys.exit(main())
