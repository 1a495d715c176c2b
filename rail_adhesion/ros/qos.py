"""rclpy QoS profiles of the pipeline's topic kinds (:data:`rail_adhesion.io.topics.QOS`)."""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from rail_adhesion.io.topics import QOS


def qos_profile(kind: str) -> QoSProfile:
    """rclpy QoS profile of a :data:`rail_adhesion.io.topics.QOS` entry."""
    spec = QOS[kind]
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST if spec.history == "keep_last" else HistoryPolicy.KEEP_ALL,
        depth=spec.depth,
        reliability=(ReliabilityPolicy.RELIABLE if spec.reliability == "reliable"
                     else ReliabilityPolicy.BEST_EFFORT),
        durability=(DurabilityPolicy.TRANSIENT_LOCAL if spec.durability == "transient_local"
                    else DurabilityPolicy.VOLATILE),
    )
