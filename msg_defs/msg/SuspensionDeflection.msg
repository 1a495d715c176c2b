# Primary suspension deflection: the wheelset relative to the suspended mass.
# header.stamp: sensor time; header.frame_id: "wheelset". Track frame: x forward, y left, z up.

std_msgs/Header header
float64 lateral_m               # lateral deflection y - y_s, + when the wheelset is left of the mass [m]
float64 lateral_variance_m2     # measurement noise variance of lateral_m [m^2]
float64 yaw_rad                 # wheelset yaw relative to the (yaw-fixed) mass, + anticlockwise from above [rad]
float64 yaw_variance_rad2       # measurement noise variance of yaw_rad [rad^2]
