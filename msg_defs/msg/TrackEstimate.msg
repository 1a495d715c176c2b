# Track curvature and cant the estimator uses at a chainage, and where they come from.
# header.stamp: sensor time; header.frame_id: "map".

uint8 DATABASE=0                # the track database as stored
uint8 MATCHED=1                 # the database, aligned with the on-board estimate (offset, scales)
uint8 ON_BOARD=2                # on-board estimate alone (no track database)

std_msgs/Header header
float64 chainage_m              # odometry chainage [m]
uint8 source                    # DATABASE, MATCHED or ON_BOARD
float64 curvature_per_m         # curvature in use, + for a right-hand curve [1/m]
float64 cant_rad                # cant in use, + when the left rail is raised [rad]
float64 onboard_curvature_per_m # on-board estimate: low-passed yaw rate over speed [1/m]
float64 onboard_cant_rad        # on-board estimate from a_nc = V^2 kappa - g theta [rad]
float64 chainage_offset_m       # matched database chainage offset (stored = true + offset) [m]
float64 chainage_offset_variance_m2  # its variance [m^2]
