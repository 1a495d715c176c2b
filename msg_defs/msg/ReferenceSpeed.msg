# Ground speed from a sensor independent of the wheels (GNSS, Doppler radar).
# header.stamp: sensor time; header.frame_id: "map".

std_msgs/Header header
float64 speed_mps               # forward ground speed [m/s]
float64 variance                # measurement noise variance of speed_mps [m^2/s^2]
