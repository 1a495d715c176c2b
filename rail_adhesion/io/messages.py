"""Conversions between the core's plain values and the pipeline's ROS 2 messages.

The only place that knows both sides: the nodes, the offline engine's recorder and the replay
use these functions, so every path writes and reads the same message contents.

Conventions (docs/interface.md): header stamps are simulation (sensor) time; frames are
``wheelset``,
``bogie``, ``track`` and ``map``; the IMU messages fill the measured axes (yaw rate about z,
lateral specific force along y) and mark the rest as unmeasured: orientation_covariance[0] = -1
(no orientation estimate, as sensor_msgs/Imu asks) and a variance of ``UNMEASURED_VARIANCE`` on
the diagonal of the axes the sensor does not measure.
"""

from __future__ import annotations

import math

import numpy as np
from builtin_interfaces.msg import Time
from rail_adhesion_msgs.msg import (
    AdhesionEvent,
    AdhesionState,
    AxleLoad,
    AxleSpeed,
    CreepForceEstimate,
    GroundTruth,
    ReferenceSpeed,
    SuspensionDeflection,
    SuspensionIdentification,
    TrackEstimate,
    TrackPosition,
    TractionDemand,
    WheelContact,
)
from sensor_msgs.msg import Imu, NavSatFix, NavSatStatus

from rail_adhesion.io.cdr import STAMP_FIELDS, MessageCodec
from rail_adhesion.io.stamps import seconds_to_ns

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


def axle_speed_message(t_ns: int, angular_velocity_radps: float, variance: float) -> AxleSpeed:
    """The axle tachometer (physics.md §4.6)."""
    msg = AxleSpeed()
    msg.header.stamp = stamp(t_ns)
    msg.header.frame_id = FRAME_WHEELSET
    msg.angular_velocity_radps = angular_velocity_radps
    msg.variance = variance
    return msg


def reference_speed_message(t_ns: int, speed_mps: float, variance: float) -> ReferenceSpeed:
    """The ground speed of a sensor independent of the wheels (physics.md §4.6)."""
    msg = ReferenceSpeed()
    msg.header.stamp = stamp(t_ns)
    msg.header.frame_id = FRAME_MAP
    msg.speed_mps = speed_mps
    msg.variance = variance
    return msg


def traction_demand_message(t_ns: int, force_n: float, wsp_active: bool) -> TractionDemand:
    """The control system's force demand and WSP state (physics.md §4.6)."""
    msg = TractionDemand()
    msg.header.stamp = stamp(t_ns)
    msg.header.frame_id = FRAME_WHEELSET
    msg.force_n = force_n
    msg.wsp_active = bool(wsp_active)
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
    (msg.latitude_deg, msg.longitude_deg, msg.heading_deg, msg.curvature_per_m,
     msg.cant_rad) = (float(v) for v in position_track_values(chainage_m, track))
    msg.chainage_variance_m2 = chainage_variance
    msg.speed_variance_m2ps2 = speed_variance
    return msg


def fix_message(t_ns: int, latitude_deg: float, longitude_deg: float,
                horizontal_variance_m2: float) -> NavSatFix:
    """The reported position as a GNSS fix (``/train/fix``): no altitude (NaN, as the message
    defines it), the chainage variance as the horizontal one (an along-track error moves the
    point along the track), the vertical one unknown (0, "diagonal known" for the other two)."""
    msg = NavSatFix()
    msg.header.stamp = stamp(t_ns)
    msg.header.frame_id = FRAME_MAP
    msg.status.status = NavSatStatus.STATUS_FIX
    msg.status.service = NavSatStatus.SERVICE_GPS
    msg.latitude, msg.longitude, msg.altitude = float(latitude_deg), float(longitude_deg), math.nan
    v = float(horizontal_variance_m2)
    msg.position_covariance = [v, 0.0, 0.0, 0.0, v, 0.0, 0.0, 0.0, 0.0]
    msg.position_covariance_type = NavSatFix.COVARIANCE_TYPE_DIAGONAL_KNOWN
    return msg


def axle_load_message(t_ns: int, load_n: float, variance: float) -> AxleLoad:
    """The load-weigh signal (/vehicle/axle_load)."""
    msg = AxleLoad()
    msg.header.stamp = stamp(t_ns)
    msg.header.frame_id = FRAME_WHEELSET
    msg.load_n = float(load_n)
    msg.variance = float(variance)
    return msg


#: TrackEstimate.source of each track_matching source name
TRACK_SOURCE_CODES = {"database": TrackEstimate.DATABASE, "matched": TrackEstimate.MATCHED,
                      "on_board": TrackEstimate.ON_BOARD}


def track_estimate_message(t_ns: int, source: str) -> TrackEstimate:
    """A /track/estimate template (its numbers are filled per grid cell by the recorder)."""
    msg = TrackEstimate()
    msg.header.stamp = stamp(t_ns)
    msg.header.frame_id = FRAME_MAP
    msg.source = TRACK_SOURCE_CODES[source]
    return msg


def identification_message(t_ns: int, identification, in_use: bool
                           ) -> SuspensionIdentification:
    """/estimator/identification from a core
    :class:`rail_adhesion.estimation.identification.Identification`."""
    msg = SuspensionIdentification()
    msg.header.stamp = stamp(t_ns)
    msg.header.frame_id = FRAME_TRACK
    i = identification
    msg.lateral_stiffness_scale = float(i.lateral_scale)
    msg.lateral_stiffness_scale_std = float(i.lateral_scale_std)
    msg.yaw_stiffness_scale = float(i.yaw_scale)
    msg.yaw_stiffness_scale_std = float(i.yaw_scale_std)
    msg.stiffness_to_mass_per_s2 = float(i.ratio_per_s2)
    msg.stiffness_to_mass_std_per_s2 = float(i.ratio_std_per_s2)
    msg.offset_mps2 = float(i.offset_mps2)
    msg.offset_std_mps2 = float(i.offset_std_mps2)
    msg.blocks = int(i.blocks)
    msg.usable = bool(i.usable)
    msg.in_use = bool(in_use)
    return msg


def position_track_values(chainage_m, track) -> tuple[np.ndarray, ...]:
    """(latitude, longitude, heading [deg], curvature [1/m], cant [rad]) the track database
    gives at a chainage or an array of them: the track part of a TrackPosition (heading NaN
    without a position). Float arrays (0-d for one chainage)."""
    lat, lon = (np.asarray(v, dtype=float) for v in track.latlon(chainage_m))
    heading = np.where(np.isfinite(lat), np.asarray(track.heading_deg(chainage_m), dtype=float),
                       np.nan)
    return (lat, lon, heading, np.asarray(track.curvature(chainage_m), dtype=float),
            np.asarray(track.cant_rad(chainage_m), dtype=float))


#: GroundTruth field ← TruthSample attribute (also the TruthRecord column).
TRUTH_FIELDS = {
    "chainage_m": "chainage_m", "condition": "condition", "segment": "segment",
    "lateral_force_n": "lateral_force_n", "yaw_moment_nm": "yaw_moment_nm",
    "flange_force_n": "flange_force_n", "curvature_per_m": "curvature_per_m",
    "cant_rad": "cant_rad", "cant_deficiency_mps2": "cant_deficiency_mps2",
    "curvature_rate_per_ms": "speed_curvature_rate_radps2",
    "irregularity_m": "irregularity_m", "lateral_m": "lateral_m",
    "lateral_rate_mps": "lateral_rate_mps", "lateral_accel_mps2": "lateral_accel_mps2",
    "yaw_rad": "yaw_rad", "yaw_rate_radps": "yaw_rate_radps", "roll_rad": "roll_rad",
    "mass_lateral_m": "mass_lateral_m", "mass_lateral_rate_mps": "mass_lateral_rate_mps",
}
#: WheelContact field ← TruthSample attribute pattern ({side} = left/right).
WHEEL_FIELDS = {
    "creepage_x": "creepage_x_{side}", "creepage_y": "creepage_y_{side}",
    "spin_per_m": "spin_{side}_per_m", "force_x_n": "force_x_{side}_n",
    "force_y_n": "force_y_{side}_n", "yaw_moment_nm": "moment_z_{side}_nm",
    "normal_load_n": "normal_{side}_n", "rolling_radius_m": "radius_{side}_m",
    "contact_angle_rad": "angle_{side}_rad",
}
_INTEGER_TRUTH = frozenset(("condition", "segment"))
#: every GroundTruth field set from a sample, as (message path, sample attribute)
_TRUTH_PATHS = tuple(TRUTH_FIELDS.items()) + tuple(
    (f"{side}.{f}", a.format(side=side)) for side in ("left", "right")
    for f, a in WHEEL_FIELDS.items())


def truth_message(t_ns: int, sample) -> GroundTruth:
    """GroundTruth from one :class:`rail_adhesion.sim.dynamics.TruthSample`."""
    msg = GroundTruth()
    msg.header.stamp = stamp(t_ns)
    msg.header.frame_id = FRAME_TRACK
    msg.left, msg.right = WheelContact(), WheelContact()
    for (path, _), value in zip(_TRUTH_PATHS, truth_values(sample), strict=True):
        target, _, name = path.rpartition(".")
        setattr(getattr(msg, target) if target else msg, name, value)
    return msg


def truth_values(sample) -> tuple:
    """The GroundTruth fields of a sample, in ``_TRUTH_PATHS`` order."""
    return tuple(int(getattr(sample, a)) if path in _INTEGER_TRUTH else getattr(sample, a)
                 for path, a in _TRUTH_PATHS)


def estimate_message(out, t_ns: int):
    """CreepForceEstimate from a core
    :class:`rail_adhesion.estimation.estimator.CreepForceEstimate`."""
    msg = CreepForceEstimate()
    msg.header.stamp = stamp(t_ns)
    msg.header.frame_id = FRAME_TRACK
    for name, value in zip(ESTIMATE_FIELDS[2:], estimate_values(out), strict=True):
        setattr(msg, name, value)
    msg.last_sensor = out.sensor
    return msg


#: the CreepForceEstimate fields :func:`estimate_values` gives (after the stamp)
#: the longitudinal channel's fields (physics.md §4.6), in LongitudinalOutput order
LONGITUDINAL_FIELDS = ("longitudinal_speed_mps", "longitudinal_acceleration_mps2",
                       "longitudinal_force_n", "creepage_x", "demand_force_n", "wsp_active")
ESTIMATE_FIELDS = (*STAMP_FIELDS, "chainage_m", "lateral_force_n", "yaw_moment_nm", "covariance",
                   "creepage_y", "creepage_x_left", "state", "state_variance", "nis", "nis_dof",
                   "response_log_likelihood", "response_nis", *LONGITUDINAL_FIELDS, "healthy")
#: numbers per field of :data:`ESTIMATE_FIELDS` after the stamp (the message's array sizes)
ESTIMATE_SIZES = tuple(int(np.size(getattr(CreepForceEstimate(), name)))
                       for name in ESTIMATE_FIELDS[2:])
#: the fields the detector reads (:func:`estimate_inputs`)
ESTIMATE_INPUT_FIELDS = (*STAMP_FIELDS, "chainage_m", "lateral_force_n", "yaw_moment_nm",
                         "creepage_y", "creepage_x_left", "covariance",
                         "response_log_likelihood", "response_nis", *LONGITUDINAL_FIELDS,
                         "healthy")


_NO_LONGITUDINAL = (math.nan, math.nan, math.nan, math.nan, math.nan, False)


def estimate_numbers(out, healthy: bool = True) -> list:
    """The CreepForceEstimate fields of a core estimate after the stamp, flat: in
    :data:`ESTIMATE_FIELDS` order, each array field element by element (what
    :meth:`MessageCodec.encode_flat` takes after the stamp; NIS 0 where undefined)."""
    numbers = [float(out.chainage_m), float(out.lateral_force_n), float(out.yaw_moment_nm),
               *np.asarray(out.force_covariance, dtype=np.float64).ravel().tolist(),
               float(out.creepage_lateral), float(out.creepage_longitudinal_left),
               *np.asarray(out.state, dtype=np.float64).tolist(),
               *np.asarray(out.state_variance, dtype=np.float64).tolist(),
               float(out.nis) if math.isfinite(out.nis) else 0.0, int(out.nis_dof)]
    numbers += map(float, out.response_log_likelihood)
    numbers += map(float, out.response_nis)
    lon = out.longitudinal
    numbers += _NO_LONGITUDINAL if lon is None else (*map(float, lon[:5]), bool(lon[5]))
    numbers.append(bool(healthy) and bool(getattr(out, "valid", True)))
    return numbers


def estimate_values(out, healthy: bool = True) -> tuple:
    """The CreepForceEstimate fields of a core estimate, in :data:`ESTIMATE_FIELDS` order after
    the stamp (:func:`estimate_numbers`, each array field as a list)."""
    numbers = estimate_numbers(out, healthy)
    values, at = [], 0
    for size in ESTIMATE_SIZES:
        values.append(numbers[at] if size == 1 else numbers[at:at + size])
        at += size
    if at != len(numbers):
        raise ValueError(f"estimate of {len(numbers)} numbers for {at} in the message")
    return tuple(values)


def adhesion_state_message(state) -> AdhesionState:
    """AdhesionState from a core :class:`rail_adhesion.detection.detector.AdhesionState`."""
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
    """AdhesionEvent from a core :class:`rail_adhesion.detection.detector.AdhesionEvent`."""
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


def estimate_inputs(values) -> tuple:
    """The detector's inputs (t_s, x, F_y, M_z, s_y, s_xL, 2×2 covariance, bank
    log-likelihoods, bank NIS, the longitudinal channel's 6 numbers with WSP as 1/0, whether
    the estimate may be judged: ``healthy``) from the :data:`ESTIMATE_INPUT_FIELDS` values."""
    sec, nanosec, x, f_y, m_z, s_y, s_x, cov, ll, nis = values[:10]
    lon = (*values[10:15], 1.0 if values[15] else 0.0)
    return (sec + 1e-9 * nanosec, x, f_y, m_z, s_y, s_x,
            ((cov[0], cov[1]), (cov[2], cov[3])), tuple(ll), tuple(nis), lon, bool(values[16]))


# -- codecs of the hot paths (cdr.MessageCodec: the same contents as the builders above) -------

#: the estimator's two readings of each sensor topic (TrackPosition: odometry)
READING_FIELDS = {
    "/train/position": ("chainage_m", "speed_mps"),
    "/wheelset/imu": ("angular_velocity.z", "linear_acceleration.y"),
    "/bogie/imu": ("angular_velocity.z", "linear_acceleration.y"),
    "/suspension/deflection": ("lateral_m", "yaw_rad"),
    "/wheelset/tacho": ("angular_velocity_radps", "variance"),
    "/train/reference_speed": ("speed_mps", "variance"),
    "/vehicle/demand": ("force_n", "wsp_active"),
}


def reading_codec(topic_name: str) -> MessageCodec:
    """Reads (stamp sec, nanosec, reading a, reading b) of :data:`READING_FIELDS` from a sensor
    topic's message in the frame the simulator uses for it."""
    templates = {
        "/train/position": lambda: TrackPosition(header=_header(FRAME_MAP)),
        "/wheelset/imu": lambda: Imu(header=_header(FRAME_WHEELSET)),
        "/bogie/imu": lambda: Imu(header=_header(FRAME_BOGIE)),
        "/suspension/deflection": lambda: SuspensionDeflection(header=_header(FRAME_WHEELSET)),
        "/wheelset/tacho": lambda: AxleSpeed(header=_header(FRAME_WHEELSET)),
        "/train/reference_speed": lambda: ReferenceSpeed(header=_header(FRAME_MAP)),
        "/vehicle/demand": lambda: TractionDemand(header=_header(FRAME_WHEELSET)),
    }
    return MessageCodec(templates[topic_name](), (*STAMP_FIELDS, *READING_FIELDS[topic_name]))


#: what the train's position reads from /train/position: the odometry and the fix (§7.14)
FIX_FIELDS = ("chainage_m", "latitude_deg", "longitude_deg")


def fix_codec() -> MessageCodec:
    """Reads (stamp sec, nanosec, *:data:`FIX_FIELDS`) from a TrackPosition message in the
    frame the simulator uses for it."""
    return MessageCodec(TrackPosition(header=_header(FRAME_MAP)), (*STAMP_FIELDS, *FIX_FIELDS))


#: the GroundTruth fields the run summary scores the estimates by (:func:`truth_codec`)
SUMMARY_TRUTH_FIELDS = ("lateral_force_n", "yaw_moment_nm", "segment", "flange_force_n")


def truth_codec() -> MessageCodec:
    """Reads (stamp sec, nanosec, *:data:`SUMMARY_TRUTH_FIELDS`) from a GroundTruth message
    in the track frame (the simulator's)."""
    return MessageCodec(GroundTruth(header=_header(FRAME_TRACK)),
                        (*STAMP_FIELDS, *SUMMARY_TRUTH_FIELDS))


def _header(frame: str):
    from std_msgs.msg import Header

    return Header(frame_id=frame)


def estimate_codec(sensor: str) -> MessageCodec:
    """:func:`estimate_message` for estimates whose last block is ``sensor``: (stamp,
    *:func:`estimate_values`)."""
    template = CreepForceEstimate()
    template.header.frame_id = FRAME_TRACK
    template.last_sensor = sensor
    return MessageCodec(template, ESTIMATE_FIELDS)


def estimate_input_codec() -> MessageCodec:
    """Reads :data:`ESTIMATE_INPUT_FIELDS` from any CreepForceEstimate in the ``track`` frame
    (the fields precede ``last_sensor``, whatever its length)."""
    template = CreepForceEstimate()
    template.header.frame_id = FRAME_TRACK
    return MessageCodec(template, ESTIMATE_INPUT_FIELDS)
