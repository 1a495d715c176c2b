"""Conversions between the core's plain values and the pipeline's ROS 2 messages.

The only place that knows both sides: the nodes, the offline engine's recorder and the replay
use these functions, so every path writes and reads the same message contents.

Conventions (contract.md): header stamps are simulation (sensor) time; frames are ``wheelset``,
``bogie``, ``track`` and ``map``; the IMU messages fill the measured axes (yaw rate about z,
lateral specific force along y) and mark the rest as unmeasured: orientation_covariance[0] = -1
(no orientation estimate, as sensor_msgs/Imu asks) and a variance of ``UNMEASURED_VARIANCE`` on
the diagonal of the axes the sensor does not measure.
"""

from __future__ import annotations

import math

from builtin_interfaces.msg import Time
from rail_adhesion_msgs.msg import (
    AdhesionEvent,
    AdhesionState,
    CreepForceEstimate,
    GroundTruth,
    SuspensionDeflection,
    TrackPosition,
    WheelContact,
)
from sensor_msgs.msg import Imu

from rail_adhesion.ros_time import seconds_to_ns

UNMEASURED_VARIANCE = 1.0e9

FRAME_WHEELSET = "wheelset"
FRAME_BOGIE = "bogie"
FRAME_TRACK = "track"
FRAME_MAP = "map"


def stamp(t_ns: int) -> Time:
    sec, nanosec = divmod(int(t_ns), 1_000_000_000)
    return Time(sec=sec, nanosec=nanosec)


def stamp_ns(header) -> int:
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


def imu_message(t_ns: int, frame: str, yaw_rate_radps: float, lateral_accel_mps2: float,
                gyro_variance: float, accel_variance: float) -> Imu:
    """A body-mounted yaw-rate gyro (z) and lateral accelerometer (y) as sensor_msgs/Imu."""
    msg = Imu()
    msg.header.stamp = stamp(t_ns)
    msg.header.frame_id = frame
    msg.orientation_covariance[0] = -1.0
    msg.angular_velocity.z = yaw_rate_radps
    msg.angular_velocity_covariance = [
        UNMEASURED_VARIANCE, 0.0, 0.0, 0.0, UNMEASURED_VARIANCE, 0.0, 0.0, 0.0, gyro_variance]
    msg.linear_acceleration.y = lateral_accel_mps2
    msg.linear_acceleration_covariance = [
        UNMEASURED_VARIANCE, 0.0, 0.0, 0.0, accel_variance, 0.0, 0.0, 0.0, UNMEASURED_VARIANCE]
    return msg


def deflection_message(t_ns: int, lateral_m: float, yaw_rad: float, lateral_variance: float,
                       yaw_variance: float) -> SuspensionDeflection:
    msg = SuspensionDeflection()
    msg.header.stamp = stamp(t_ns)
    msg.header.frame_id = FRAME_WHEELSET
    msg.lateral_m = lateral_m
    msg.lateral_variance_m2 = lateral_variance
    msg.yaw_rad = yaw_rad
    msg.yaw_variance_rad2 = yaw_variance
    return msg


def position_message(t_ns: int, chainage_m: float, speed_mps: float, track,
                     chainage_variance: float = 0.0, speed_variance: float = 0.0
                     ) -> TrackPosition:
    """Odometry plus what the track database says at the measured chainage."""
    msg = TrackPosition()
    msg.header.stamp = stamp(t_ns)
    msg.header.frame_id = FRAME_MAP
    msg.chainage_m = chainage_m
    msg.speed_mps = speed_mps
    lat, lon = track.latlon(chainage_m)
    msg.latitude_deg = float(lat)
    msg.longitude_deg = float(lon)
    msg.heading_deg = float(track.heading_deg(chainage_m)) if math.isfinite(lat) else math.nan
    msg.curvature_per_m = float(track.curvature(chainage_m))
    msg.cant_rad = float(track.cant_rad(chainage_m))
    msg.chainage_variance_m2 = chainage_variance
    msg.speed_variance_m2ps2 = speed_variance
    return msg


def _wheel(sample, side: str) -> WheelContact:
    w = WheelContact()
    w.creepage_x = getattr(sample, f"creepage_x_{side}")
    w.creepage_y = getattr(sample, f"creepage_y_{side}")
    w.spin_per_m = getattr(sample, f"spin_{side}_per_m")
    w.force_x_n = getattr(sample, f"force_x_{side}_n")
    w.force_y_n = getattr(sample, f"force_y_{side}_n")
    w.yaw_moment_nm = getattr(sample, f"moment_z_{side}_nm")
    w.normal_load_n = getattr(sample, f"normal_{side}_n")
    w.rolling_radius_m = getattr(sample, f"radius_{side}_m")
    w.contact_angle_rad = getattr(sample, f"angle_{side}_rad")
    return w


def truth_message(t_ns: int, sample) -> GroundTruth:
    """GroundTruth from one :class:`rail_adhesion.dynamics.TruthSample`."""
    msg = GroundTruth()
    msg.header.stamp = stamp(t_ns)
    msg.header.frame_id = FRAME_TRACK
    msg.chainage_m = sample.chainage_m
    msg.condition = int(sample.condition)
    msg.segment = int(sample.segment)
    msg.lateral_force_n = sample.lateral_force_n
    msg.yaw_moment_nm = sample.yaw_moment_nm
    msg.flange_force_n = sample.flange_force_n
    msg.curvature_per_m = sample.curvature_per_m
    msg.cant_rad = sample.cant_rad
    msg.cant_deficiency_mps2 = sample.cant_deficiency_mps2
    msg.curvature_rate_per_ms = sample.speed_curvature_rate_radps2
    msg.irregularity_m = sample.irregularity_m
    msg.lateral_m = sample.lateral_m
    msg.lateral_rate_mps = sample.lateral_rate_mps
    msg.lateral_accel_mps2 = sample.lateral_accel_mps2
    msg.yaw_rad = sample.yaw_rad
    msg.yaw_rate_radps = sample.yaw_rate_radps
    msg.roll_rad = sample.roll_rad
    msg.mass_lateral_m = sample.mass_lateral_m
    msg.mass_lateral_rate_mps = sample.mass_lateral_rate_mps
    msg.left = _wheel(sample, "left")
    msg.right = _wheel(sample, "right")
    return msg


def estimate_message(out, t_ns: int):
    """CreepForceEstimate from a core :class:`rail_adhesion.estimator.CreepForceEstimate`."""
    msg = CreepForceEstimate()
    msg.header.stamp = stamp(t_ns)
    msg.header.frame_id = FRAME_TRACK
    msg.chainage_m = float(out.chainage_m)
    msg.lateral_force_n = float(out.lateral_force_n)
    msg.yaw_moment_nm = float(out.yaw_moment_nm)
    msg.covariance = [float(v) for v in out.force_covariance.ravel()]
    msg.creepage_y = float(out.creepage_lateral)
    msg.creepage_x_left = float(out.creepage_longitudinal_left)
    msg.state = [float(v) for v in out.state]
    msg.state_variance = [float(v) for v in out.state_variance]
    msg.nis = float(out.nis) if math.isfinite(out.nis) else 0.0
    msg.nis_dof = int(out.nis_dof)
    msg.response_log_likelihood = [float(v) for v in out.response_log_likelihood]
    msg.response_nis = [float(v) for v in out.response_nis]
    msg.last_sensor = out.sensor
    msg.healthy = True
    return msg


def adhesion_state_message(state) -> AdhesionState:
    """AdhesionState from a core :class:`rail_adhesion.detector.AdhesionState`."""
    msg = AdhesionState()
    msg.header.stamp = stamp(seconds_to_ns(state.stamp_s))
    msg.header.frame_id = state.frame_id
    msg.chainage_m = float(state.chainage_m)
    msg.window_start_m = float(state.window_start_m)
    msg.condition = int(state.condition)
    msg.probabilities = [float(p) for p in state.probabilities]
    msg.excitation_ok = bool(state.excitation_ok)
    msg.excitation = float(state.excitation)
    msg.slope_ratio_lateral = float(state.slope_ratio_lateral)
    msg.slope_ratio_longitudinal = float(state.slope_ratio_longitudinal)
    msg.confidence = float(state.confidence)
    msg.flange_contact = bool(state.flange_contact)
    return msg


def adhesion_event_message(event) -> AdhesionEvent:
    """AdhesionEvent from a core :class:`rail_adhesion.detector.AdhesionEvent`."""
    msg = AdhesionEvent()
    msg.header.stamp = stamp(seconds_to_ns(event.stamp_s))
    msg.header.frame_id = event.frame_id
    msg.event_id = int(event.event_id)
    msg.status = int(event.status)
    msg.condition = int(event.condition)
    msg.start_chainage_m = float(event.start_chainage_m)
    msg.end_chainage_m = float(event.end_chainage_m)
    msg.latitude_deg = float(event.latitude_deg)
    msg.longitude_deg = float(event.longitude_deg)
    msg.end_latitude_deg = float(event.end_latitude_deg)
    msg.end_longitude_deg = float(event.end_longitude_deg)
    msg.confidence = float(event.confidence)
    msg.min_slope_ratio = float(event.min_slope_ratio)
    return msg


def estimate_fields(msg) -> tuple:
    """The detector's inputs from a CreepForceEstimate message."""
    return (
        msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec,
        msg.chainage_m,
        msg.lateral_force_n,
        msg.yaw_moment_nm,
        msg.creepage_y,
        msg.creepage_x_left,
        ((msg.covariance[0], msg.covariance[1]), (msg.covariance[2], msg.covariance[3])),
        tuple(msg.response_log_likelihood),
        tuple(msg.response_nis),
    )
