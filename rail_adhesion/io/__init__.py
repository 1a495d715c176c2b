"""io: messages, topics and bags (docs/interface.md "Topics", "Bags"); rclpy only to (de)serialise.

- ``bag``: ``BagWriter``, ``BagReader``, ``BagError``, ``recover_bag``, ``bag_is_complete``,
  ``write_run_info``, ``read_run_info``, ``extract_scenario``.
- ``cdr``: ``CdrLayout``, ``CdrReader``, ``MessageCodec``, ``encode_batch`` (batch CDR).
- ``mcap_writer``: ``McapBulkWriter`` (many messages at once).
- ``messages``: conversions between the core's values and the ROS 2 messages.
- ``stamps``: ``seconds_to_ns``, ``seconds_to_ns_array``, ``ns_to_seconds``.
- ``topics``: ``Topic``, ``QosSpec``, ``qos_profile_dict``.
"""
