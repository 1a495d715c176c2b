# The train's position from the odometry and the GNSS fixes (docs/estimator.md §7.14): the
# chainage and latitude/longitude that the detector reports for windows and events.
# Read by rail_adhesion.estimation.positioning.load_positioning_config(); every key required.
# Values from the sensors' published figures and the reasoning given here; none tuned.
positioning:
  enabled: true                 # false: the detector reports the odometry as it reads
  fix_rate_hz: 10.0             # [Hz] fixes used per second: a receiver gives 1–10 Hz, and its
                                #   errors are correlated over about a second (the position
                                #   message carries one at every sample)
  fix_noise_m: 4.0              # [m] 1σ of a fix along the track: open sky 2–5 m per axis
  initial_offset_std_m: 5.0     # [m] prior 1σ of b: the odometry is set at a known start point
  initial_scale_std: 0.02       # [-] prior 1σ of c − 1: tachometers err by 0.5–2 %
  offset_drift_m2_per_m: 0.01   # [m²/m] random walk of b (slips and slides: ≈ 3 m per km)
  scale_drift_per_m: 1.0e-9     # [1/m] random walk of c (wheel wear: ≈ 0.1 % per 1000 km is far
                                #   slower; this lets c follow ≈ 0.1 % per km)
  gate_sigma: 5.0               # [-] a fix whose innovation exceeds this many σ is not used
                                #   (multipath, a fix off this line)
  search_m: 150.0               # [m] the fix is projected on the database within this of the
                                #   predicted position (the prior's 3σ at 2 km is ≈ 120 m)
  max_lateral_m: 30.0           # [m] a fix farther than this from the database's centre line is
                                #   not on this line (parallel lines lie ≥ 4 m apart: a gross
                                #   error only)
  chord_m: 200.0                # [m] without a database: odometry between the chained fixes
                                #   (a chord's bias on a 1500 m curve is 0.02 m)
  history_s: 3600.0             # [s] the filter's states kept to place late readings (bounded)
