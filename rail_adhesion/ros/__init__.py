"""The ROS 2 side of the pipeline: the ROS engine and the nodes' shared plumbing.

Public names:

- :mod:`rail_adhesion.ros.engine`: ``run_pipeline`` (simulator, estimator, detector, recorder in
  one process or as node processes) and ``run_replay`` (a bag through estimator and detector);
  imported on the offline path too, so it imports rclpy only when a graph runs;
- :mod:`rail_adhesion.ros.nodes`: the node classes and executables;
- :mod:`rail_adhesion.ros.stream`: ``StreamReporter``, ``StreamMonitor``, ``read_status``,
  ``ProducerStream``, ``ConsumerStream`` (announce, start, flow control, end of stream);
- :mod:`rail_adhesion.ros.params`: ``declare_from_file``, ``declare_tree``, the shared
  parameters; :mod:`rail_adhesion.ros.qos`: ``qos_profile``;
  :mod:`rail_adhesion.ros.diagnostics`: ``Diagnostics``; :mod:`rail_adhesion.ros.nonfinite`:
  ``nonfinite_fields``, ``NonfiniteScreen``;
- :mod:`rail_adhesion.ros.spin`: ``ros_environment``, ``make_executor``, ``spin_until``,
  ``spin_nodes``, ``spin_node``, ``run_nodes``.
"""
