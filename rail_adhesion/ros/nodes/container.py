"""Node container: several pipeline nodes in one process, on one executor (composition).

The hosted nodes are the node executables' own (simulator, estimator, detector, recorder,
replay), in one rclpy context: what they send each other stays in the process (one DDS
participant, no inter-process transport), which on a small CPU costs far less than a process
per node — e.g. the simulator (standing in for the sensors) in its own process and the
estimator, detector and recorder composed here.

Parameters given with ``-p`` apply to every hosted node (each takes the ones it declares, so
``-p scenario:=…`` reaches all of them). The container ends once its recorder has closed the
bag, if it hosts one, else at SIGINT/SIGTERM. Hosted nodes keep the process's priority (a
node's ``niceness`` parameter applies to a node executable of its own only).
"""

from __future__ import annotations

import sys

from rclpy.node import Node

from rail_adhesion.ros.nodes.detector import DetectorNode
from rail_adhesion.ros.nodes.estimator import EstimatorNode
from rail_adhesion.ros.nodes.recorder import RecorderNode
from rail_adhesion.ros.nodes.replay import ReplayNode
from rail_adhesion.ros.nodes.simulator import SimulatorNode
from rail_adhesion.ros.params import declare_tree
from rail_adhesion.ros.spin import run_nodes

NODE_NAME = "container"
NODE_PARAMETERS = {
    "nodes": (["estimator", "detector", "recorder"],
              "pipeline nodes to host in this process, in this order (simulator, estimator, "
              "detector, recorder, replay)"),
}
#: the nodes a container can host, by name
NODE_CLASSES = {"simulator": SimulatorNode, "estimator": EstimatorNode,
                "detector": DetectorNode, "recorder": RecorderNode, "replay": ReplayNode}


class ContainerNode(Node):
    """The container's own node: its parameters (:data:`NODE_PARAMETERS`)."""

    def __init__(self, context=None) -> None:
        super().__init__(NODE_NAME, context=context)

    def hosted_names(self) -> list[str]:
        """The ``nodes`` parameter, validated: distinct names of :data:`NODE_CLASSES`."""
        wanted = declare_tree(self, {k: v for k, (v, _) in NODE_PARAMETERS.items()},
                              {k: doc for k, (_, doc) in NODE_PARAMETERS.items()})["nodes"]
        unknown = [n for n in wanted if n not in NODE_CLASSES]
        if unknown or not wanted or len(set(wanted)) != len(wanted):
            raise ValueError(f"parameter nodes: distinct names among {', '.join(NODE_CLASSES)} "
                             f"(got {list(wanted)})")
        return list(wanted)


def build(context, nodes: list):
    """Make the container's own node, then the hosted nodes in order (each appended to
    ``nodes`` as soon as it exists, so that it is closed whatever follows); returns the stop
    condition (the recorder's bag closed, or never)."""
    own = ContainerNode(context)
    nodes.append(own)
    hosted = {}
    for name in own.hosted_names():
        hosted[name] = NODE_CLASSES[name](context)
        nodes.append(hosted[name])
    recorder = hosted.get("recorder")
    if recorder is None:
        return lambda: False  # until SIGINT/SIGTERM
    return lambda: recorder.done


def main(args=None) -> int:
    return run_nodes(build, args)


if __name__ == "__main__":
    sys.exit(main())
