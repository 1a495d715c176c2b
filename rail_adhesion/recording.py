"""Write a run's values to a bag as the pipeline's messages (offline engine's recorder)."""

from __future__ import annotations

from pathlib import Path

from rail_adhesion import ros_messages as rm
from rail_adhesion import topics
from rail_adhesion.bag import BagWriter, write_run_info
from rail_adhesion.engine import EstimateRecord, PipelineRun, SimulationRun


def write_simulation(bag: BagWriter, run: SimulationRun) -> int:
    """Sensor topics, position and ground truth of every sample; returns the message count."""
    truth, readings, var = run.truth, run.readings, run.sensor_variances
    track = run.scenario.track
    for topic in topics.SIMULATOR_TOPICS:
        bag.add_topic(topic)
    written = 0
    for k in range(len(truth)):
        t_ns = rm.seconds_to_ns(float(truth.t_s[k]))
        bag.write_message(topics.WHEELSET_IMU.name, t_ns, rm.imu_message(
            t_ns, rm.FRAME_WHEELSET, float(readings["wheelset_gyro"][k]),
            float(readings["wheelset_accelerometer"][k]),
            var["wheelset_gyro"], var["wheelset_accelerometer"]))
        bag.write_message(topics.BOGIE_IMU.name, t_ns, rm.imu_message(
            t_ns, rm.FRAME_BOGIE, float(readings["bogie_gyro"][k]),
            float(readings["bogie_accelerometer"][k]),
            var["bogie_gyro"], var["bogie_accelerometer"]))
        bag.write_message(topics.SUSPENSION.name, t_ns, rm.deflection_message(
            t_ns, float(readings["suspension_lateral_deflection"][k]),
            float(readings["suspension_yaw_deflection"][k]),
            var["suspension_lateral_deflection"], var["suspension_yaw_deflection"]))
        bag.write_message(topics.POSITION.name, t_ns, rm.position_message(
            t_ns, float(readings["odometry_chainage"][k]), float(readings["odometry_speed"][k]),
            track, var["odometry_chainage"], var["odometry_speed"]))
        bag.write_message(topics.GROUND_TRUTH.name, t_ns, rm.truth_message(t_ns, truth.sample(k)))
        written += 5
    return written


def write_detections(bag: BagWriter, estimates: EstimateRecord, detections: list) -> int:
    """Creep-force estimates, adhesion states and events, as the estimator and detector
    nodes publish them (ROS engine) — the same conversions, so the same messages."""
    from rail_adhesion.detector import AdhesionEvent

    for topic in topics.ESTIMATE_TOPICS:
        bag.add_topic(topic)
    for t_ns, e in zip(estimates.t_ns.tolist(), estimates.estimates, strict=True):
        bag.write_message(topics.CREEP_FORCES.name, t_ns, rm.estimate_message(e, t_ns))
    for d in detections:
        if isinstance(d, AdhesionEvent):
            msg = rm.adhesion_event_message(d)
            bag.write_message(topics.ADHESION_EVENTS.name, rm.stamp_ns(msg.header), msg)
        else:
            msg = rm.adhesion_state_message(d)
            bag.write_message(topics.ADHESION_STATE.name, rm.stamp_ns(msg.header), msg)
    return len(estimates.estimates) + len(detections)


def record_simulation(out_dir: str | Path, run: SimulationRun) -> Path:
    with BagWriter(out_dir) as bag:
        write_simulation(bag, run)
    return Path(out_dir)


def record_pipeline(out_dir: str | Path, result: PipelineRun) -> Path:
    """The offline engine's bag: the topics the ROS engine's recorder writes."""
    with BagWriter(out_dir) as bag:
        write_run_info(bag, result.simulation.scenario)
        write_simulation(bag, result.simulation)
        write_detections(bag, result.estimates, result.detections)
    return Path(out_dir)
