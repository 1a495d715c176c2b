# Kalman-Bucy estimate of the creep forces of the rails on the wheelset (track frame, x forward,
# y left, z up) with the reduced-order lateral/yaw model's state.
# header.stamp: time of the last measurement applied; header.frame_id: "track".

std_msgs/Header header
float64 chainage_m              # chainage of the estimate [m]
float64 lateral_force_n         # estimated total lateral creep force F_y [N]
float64 yaw_moment_nm           # estimated creep yaw moment M_z [N m]
float64[4] covariance           # row-major 2x2 covariance of (F_y, M_z) [N^2, N^2 m; N^2 m, N^2 m^2]

float64 creepage_y              # estimated lateral creepage s_y = ydot/V - psi [-]
float64 creepage_x_left         # estimated longitudinal creepage of the left wheel [-] (right = -left)

# State x = [y m, ydot m/s, psi rad, psidot rad/s, y_s m, ydot_s m/s, F_y N, M_z N m]
float64[8] state
float64[8] state_variance       # diagonal of the state covariance (units squared as above)

float64 nis                     # normalised innovation squared of the last measurement block [-]
uint32 nis_dof                  # degrees of freedom of nis (size of the block)

# Dynamic-response likelihood bank (rail_adhesion.response_bank), per adhesion condition in the
# order DRY, WET, LOW, VERY_LOW: innovation log-likelihood of this sample under that condition's
# creep slope [-] and its NIS (chi-square, 5 dof) [-]. NaN while the bank settles, below its
# minimum speed, or when this stamp did not bring every one of its five sensor blocks.
float64[4] response_log_likelihood
float64[4] response_nis
# Longitudinal channel (physics.md §4.6; runs with a speed profile): from the reference speed,
# the axle tachometer and the control system's demand. NaN where nothing is estimated (no
# longitudinal sensors, below the minimum speed); demand NaN and wsp_active false without them.
float64 longitudinal_speed_mps  # filtered reference ground speed V [m/s]
float64 longitudinal_acceleration_mps2  # its rate dV/dt [m/s^2]
float64 longitudinal_force_n    # creep force F_xL + F_xR = m_t dV/dt + R(V) [N]
float64 creepage_x              # common longitudinal creepage (V - r0 omega) / V [-]
float64 demand_force_n          # the demand at the rails, traction + / brake - [N]
bool wsp_active                 # wheel-slide protection acting at this stamp
# healthy: before last_sensor, so that the detector reads all its inputs at fixed offsets
bool healthy                    # false after a divergence reset, with no sensor, or not yet valid
string last_sensor              # name of the last measurement block applied
