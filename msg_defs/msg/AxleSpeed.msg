# Axle tachometer: the wheelset's angular velocity about its axle.
# header.stamp: sensor time; header.frame_id: "wheelset".

std_msgs/Header header
float64 angular_velocity_radps  # wheelset angular velocity, + when rolling forward [rad/s]
float64 variance                # measurement noise variance of angular_velocity_radps [rad^2/s^2]
