"""ROS 2 nodes: thin adapters that convert messages and call the core.

Public names, one module each with its ``main`` (the node executable): ``SimulatorNode``,
``EstimatorNode``, ``DetectorNode``, ``RecorderNode``, ``ReplayNode``, and the container
(``ContainerNode``, ``NODE_CLASSES``) that hosts several of them in one process. Each class is
built as ``Node(context, overrides, name)``: ``overrides`` = {parameter: value}, as ``-p``.
"""
