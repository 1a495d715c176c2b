# Position of the vehicle along the route (odometry + track database).
# header.stamp: sensor time; header.frame_id: "map".

std_msgs/Header header
float64 chainage_m              # distance along the route from its start [m]
float64 speed_mps               # forward speed [m/s]
float64 latitude_deg            # WGS84 latitude; NaN when the route has no geographic origin [deg]
float64 longitude_deg           # WGS84 longitude; NaN when the route has no geographic origin [deg]
float64 heading_deg             # compass heading of the track, clockwise from north; NaN without origin [deg]
float64 curvature_per_m         # design curvature at chainage_m, + for a right-hand curve [1/m]
float64 cant_rad                # design cant at chainage_m, + when the left rail is raised [rad]
float64 chainage_variance_m2    # odometry chainage noise variance [m^2]
float64 speed_variance_m2ps2    # odometry speed noise variance [m^2/s^2]
