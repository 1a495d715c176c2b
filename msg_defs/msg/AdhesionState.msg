# Adhesion level inferred over a distance window from the creep-force estimates.
# header.stamp: time at the end of the window; header.frame_id: "track".

uint8 DRY=0
uint8 WET=1
uint8 LOW=2
uint8 VERY_LOW=3
uint8 NORMAL=4                 # Dry or Wet, not Low or Very Low; which one the evidence cannot tell
uint8 UNKNOWN=255

std_msgs/Header header
float64 chainage_m              # chainage at the end of the window [m]
float64 window_start_m          # chainage at the start of the window [m]
uint8 condition                 # DRY..VERY_LOW, NORMAL, or UNKNOWN when excitation_ok is false
float32[4] probabilities        # P(DRY), P(WET), P(LOW), P(VERY_LOW) [-], summing to 1 (all 0 when UNKNOWN)
bool excitation_ok              # true when the window held enough creepage excitation to classify
float64 excitation              # excitation measure of the window (mean squared creepage) [-]
float64 slope_ratio_lateral     # fitted lateral creep slope / nominal Kalker slope [-] (NaN if not fitted)
float64 slope_ratio_longitudinal  # fitted longitudinal creep slope / nominal Kalker slope [-] (NaN if not fitted)
float64 confidence              # probability of the reported condition [-]
bool flange_contact             # true when the window showed flange contact (excluded from the fit)
