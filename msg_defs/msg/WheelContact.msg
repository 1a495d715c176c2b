# Contact state of one wheel at its tread contact (simulator truth).
# Creepages are dimensionless (slip velocity / forward speed); forces act from the rail ON THE
# WHEEL in the contact-plane axes (x forward, y to the left), so they oppose the creepage.

float64 creepage_x          # longitudinal creepage s_x [-]
float64 creepage_y          # lateral creepage s_y [-]
float64 spin_per_m          # spin creepage phi_s [1/m]
float64 force_x_n           # longitudinal creep force F_x [N]
float64 force_y_n           # lateral creep force F_y (contact plane) [N]
float64 yaw_moment_nm       # spin creep moment M_z about the contact normal [N m]
float64 normal_load_n       # normal load N [N]
float64 rolling_radius_m    # rolling radius r at the contact [m]
float64 contact_angle_rad   # contact angle delta^T to the track plane, positive magnitude [rad]
