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

from rail_adhesion.ros.nodes._common import declare_tree, run_nodes

NODE_NAME = "container"
NODE_PARAMETERS = {
    "nodes": (["estimator", "detector", "recorder"],
              "pipeline nodes to host in this process, in this order (simulator, estimator, "
              "detector, recorder, replay)"),
}


def _factories() -> dict:
    from rail_adhesion.ros.nodes import detector, estimator, recorder, replay, simulator

    return {"simulator": simulator.make_node, "estimator": estimator.make_node,
            "detector": detector.make_node, "recorder": recorder.make_node,
            "replay": replay.make_node}


def build(context, nodes: list):
    """Make the container's own node (its parameters), then the hosted nodes in order;
    returns the stop condition (the recorder's bag closed, or never)."""
    from rclpy.node import Node

    own = Node(NODE_NAME, context=context)
    nodes.append(own)
    wanted = declare_tree(own, {k: v for k, (v, _) in NODE_PARAMETERS.items()},
                          {k: doc for k, (_, doc) in NODE_PARAMETERS.items()})["nodes"]
    factories = _factories()
    unknown = [n for n in wanted if n not in factories]
    if unknown or not wanted or len(set(wanted)) != len(wanted):
        raise ValueError(f"parameter nodes: distinct names among {', '.join(factories)} "
                         f"(got {list(wanted)})")
    hosted = {}
    for name in wanted:
        hosted[name] = factories[name](context)
        nodes.append(hosted[name])
    recorder = hosted.get("recorder")
    if recorder is None:
        return lambda: False  # until SIGINT/SIGTERM
    return lambda: recorder.done


def main(args=None) -> int:
    return run_nodes(build, args)


if __name__ == "__main__":
    sys.exit(main())
