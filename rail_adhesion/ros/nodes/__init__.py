"""ROS 2 nodes: thin adapters that convert messages and call the core.

Public names, one module each with its ``main`` (the node executable): ``SimulatorNode``,
``EstimatorNode``, ``DetectorNode``, ``RecorderNode``, ``ReplayNode``, and the container
(``ContainerNode``, ``NODE_CLASSES``) that hosts several of them in one process. A pipeline
node is built as ``SimulatorNode(context, overrides, name)`` etc.: ``overrides`` =
{parameter: value}, as ``-p`` gives them.
"""
