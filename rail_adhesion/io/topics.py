"""The pipeline's topics, their types and QoS (docs/interface.md), as plain data.

The ROS nodes build rclpy QoS profiles from these tables and the recorder writes them into the
bag's ``offered_qos_profiles``, so a bag states the QoS its topics were offered with.
"""

from __future__ import annotations

from dataclasses import dataclass

# Sensor samples must not be lost between simulator, recorder and estimator (every sample is
# counted), so sensors are RELIABLE with a deep queue rather than the usual best-effort
# sensor-data profile. Events must survive late joiners: TRANSIENT_LOCAL.


@dataclass(frozen=True)
class QosSpec:
    reliability: str  # "reliable" | "best_effort"
    durability: str  # "volatile" | "transient_local"
    depth: int
    history: str = "keep_last"


QOS = {
    "sensor": QosSpec("reliable", "volatile", 1000),
    "stream": QosSpec("reliable", "volatile", 1000),
    "latched": QosSpec("reliable", "transient_local", 1),
    "events": QosSpec("reliable", "transient_local", 1000),
    "clock": QosSpec("best_effort", "volatile", 1),
    # each node's latest status survives for late joiners (the end of a stream is never missed)
    "status": QosSpec("reliable", "transient_local", 50),
}


@dataclass(frozen=True)
class Topic:
    name: str
    type_name: str  # pkg/msg/Type
    qos: str  # key of QOS


MSGS = "rail_adhesion_msgs/msg/"

WHEELSET_IMU = Topic("/wheelset/imu", "sensor_msgs/msg/Imu", "sensor")
BOGIE_IMU = Topic("/bogie/imu", "sensor_msgs/msg/Imu", "sensor")
SUSPENSION = Topic(
    "/suspension/deflection", MSGS + "SuspensionDeflection", "sensor"
)
POSITION = Topic("/train/position", MSGS + "TrackPosition", "sensor")
# the reported position again as a GNSS fix, for map views (Foxglove's Map panel)
FIX = Topic("/train/fix", "sensor_msgs/msg/NavSatFix", "sensor")
GROUND_TRUTH = Topic("/sim/ground_truth", MSGS + "GroundTruth", "sensor")
# the longitudinal sensors, published in runs with a speed profile (physics.md §4.6)
AXLE_SPEED = Topic("/wheelset/tacho", MSGS + "AxleSpeed", "sensor")
REFERENCE_SPEED = Topic("/train/reference_speed", MSGS + "ReferenceSpeed", "sensor")
TRACTION_DEMAND = Topic("/vehicle/demand", MSGS + "TractionDemand", "sensor")
LONGITUDINAL_TOPICS = (AXLE_SPEED, REFERENCE_SPEED, TRACTION_DEMAND)
CREEP_FORCES = Topic(
    "/adhesion/creep_forces", MSGS + "CreepForceEstimate", "stream"
)
ADHESION_STATE = Topic("/adhesion/state", MSGS + "AdhesionState", "stream")
ADHESION_EVENTS = Topic("/adhesion/events", MSGS + "AdhesionEvent", "events")
DIAGNOSTICS = Topic("/diagnostics", "diagnostic_msgs/msg/DiagnosticArray", "stream")
CLOCK = Topic("/clock", "rosgraph_msgs/msg/Clock", "clock")
STATUS = Topic("/pipeline/status", MSGS + "StreamStatus", "status")
# the load-weigh signal: a reading a second from the first stamp (docs/estimator.md §7.10)
AXLE_LOAD = Topic("/vehicle/axle_load", MSGS + "AxleLoad", "sensor")
TRACK_ESTIMATE = Topic("/track/estimate", MSGS + "TrackEstimate", "stream")
# the identified suspension (docs/estimator.md §7.12), one message per averaging block
IDENTIFICATION = Topic("/estimator/identification", MSGS + "SuspensionIdentification", "stream")

SENSOR_TOPICS = (WHEELSET_IMU, BOGIE_IMU, SUSPENSION, POSITION)
SIMULATOR_TOPICS = (*SENSOR_TOPICS, FIX, GROUND_TRUTH)
ESTIMATE_TOPICS = (CREEP_FORCES, ADHESION_STATE, ADHESION_EVENTS)
#: what a replay feeds from a recorded bag unless told otherwise (``--topics``)
REPLAYED_TOPICS = (*SENSOR_TOPICS, *LONGITUDINAL_TOPICS, FIX, GROUND_TRUTH, AXLE_LOAD)
ALL_TOPICS = (*SIMULATOR_TOPICS, AXLE_LOAD, *ESTIMATE_TOPICS, DIAGNOSTICS)
BY_NAME = {t.name: t for t in (*ALL_TOPICS, *LONGITUDINAL_TOPICS, CLOCK, STATUS, TRACK_ESTIMATE,
                               IDENTIFICATION)}

_INFINITE = {"sec": 9223372036, "nsec": 854775807}  # rmw's "infinite" duration as rosbag2 writes it


def qos_profile_dict(kind: str) -> dict:
    """One offered QoS profile in rosbag2's metadata (version 9) form."""
    spec = QOS[kind]
    return {
        "history": spec.history,
        "depth": spec.depth,
        "reliability": spec.reliability,
        "durability": spec.durability,
        "deadline": dict(_INFINITE),
        "lifespan": dict(_INFINITE),
        "liveliness": "automatic",
        "liveliness_lease_duration": dict(_INFINITE),
        "avoid_ros_namespace_conventions": False,
    }
