"""Write a run's values to a bag as the pipeline's messages (offline engine's recorder)."""

from __future__ import annotations

from pathlib import Path

from rail_adhesion import ros_messages as rm
from rail_adhesion import topics
from rail_adhesion.bag import BagWriter
from rail_adhesion.engine import SimulationRun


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


def record_simulation(out_dir: str | Path, run: SimulationRun) -> Path:
    with BagWriter(out_dir) as bag:
        write_simulation(bag, run)
    return Path(out_dir)
