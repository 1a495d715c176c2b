# Simulator ground truth at one sample. Forces act from the rails on the wheelset in the track
# frame (x forward, y left, z up). The creep-force totals include the tread contacts only; the
# flange contact force is reported separately in flange_force_n.
# header.stamp: simulation time; header.frame_id: "track".

uint8 DRY=0
uint8 WET=1
uint8 LOW=2
uint8 VERY_LOW=3
uint8 UNKNOWN=255

uint8 SEGMENT_STRAIGHT=0
uint8 SEGMENT_TRANSITION=1
uint8 SEGMENT_CURVE=2

std_msgs/Header header
float64 chainage_m              # distance along the route [m]
uint8 condition                 # true adhesion condition under the wheelset (DRY..VERY_LOW)
uint8 segment                   # SEGMENT_* of the track at chainage_m

float64 lateral_force_n         # total lateral creep force F_yL + F_yR, track frame [N]
float64 yaw_moment_nm           # creep yaw moment a (F_xR - F_xL) + M_zL + M_zR about the wheelset centre [N m]
float64 flange_force_n          # lateral flange contact force, 0 on the tread [N]

float64 curvature_per_m         # design curvature, + right-hand curve [1/m]
float64 cant_rad                # design cant, + left rail raised [rad]
float64 cant_deficiency_mps2    # unbalanced lateral acceleration a_nc = V^2 kappa - g theta_c [m/s^2]
float64 curvature_rate_per_ms   # d(V kappa)/dt, the transition yaw-acceleration input [1/s^2]
float64 irregularity_m          # lateral alignment irregularity y_t of the rails [m]

float64 lateral_m               # wheelset lateral displacement y, track frame, + left [m]
float64 lateral_rate_mps        # dy/dt [m/s]
float64 lateral_accel_mps2      # d2y/dt2 [m/s^2]
float64 yaw_rad                 # wheelset yaw psi relative to the track, + anticlockwise [rad]
float64 yaw_rate_radps          # dpsi/dt relative to the track [rad/s]
float64 roll_rad                # wheelset roll phi relative to the track, + left side up [rad]
float64 mass_lateral_m          # suspended-mass lateral displacement y_s [m]
float64 mass_lateral_rate_mps   # dy_s/dt [m/s]

WheelContact left               # left wheel (contact at y = +a)
WheelContact right              # right wheel (contact at y = -a)
