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
string last_sensor              # name of the last measurement block applied
bool healthy                    # false after a divergence reset or while no sensor is arriving
