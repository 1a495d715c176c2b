# On-line identification of the primary suspension (docs/estimator.md §7.12): stiffness scales
# against the nominal vehicle, with their uncertainty. One message per closed averaging block.
# header.stamp: sensor time of the block's last sample; header.frame_id: "track".

std_msgs/Header header
float64 lateral_stiffness_scale         # identified k_y / nominal k_y [-] (NaN before the fit)
float64 lateral_stiffness_scale_std     # its 1 sigma, the load-weigh reading's share included [-]
float64 yaw_stiffness_scale             # identified k_psi / nominal k_psi [-]
float64 yaw_stiffness_scale_std         # its 1 sigma [-] (NaN: k_psi kept nominal)
float64 stiffness_to_mass_per_s2        # fitted k_y / M_s [1/s^2]
float64 stiffness_to_mass_std_per_s2    # its 1 sigma [1/s^2]
float64 offset_mps2                     # fitted constant: bogie accelerometer offset - (k_y/M_s) x lateral deflection offset [m/s^2]
float64 offset_std_mps2                 # its 1 sigma [m/s^2]
uint32 blocks                           # averaging blocks in the fit
bool usable                             # the fit is good enough for the estimator's model
bool in_use                             # the estimator runs on the identified stiffness
