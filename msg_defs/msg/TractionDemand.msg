# The vehicle control system's traction / brake demand for this wheelset, and its WSP state.
# header.stamp: sensor time; header.frame_id: "wheelset".

std_msgs/Header header
float64 force_n                 # demanded longitudinal force at the rails: traction + / brake - [N]
bool wsp_active                 # wheel-slide protection (or anti-slip) is acting on this wheelset
