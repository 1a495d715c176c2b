# Track inputs of the estimator and the detector: the database, the database aligned with the
# on-board estimate (map matching), or the on-board estimate alone (docs/estimator.md §7.11).
# Read by rail_adhesion.estimation.track_matching.load_track_match_config(); every key required.
# Values chosen on config/scenarios/suite (the tuning set) and by the reasoning given here.
track_matching:
  source: database              # database | matched | on_board (run --no-track-database: on_board)
  grid_m: 1.0                   # [m] odometry grid of the on-board profile (≈ 17 samples a cell at
                                #   30 m/s, 500 Hz)
  filter_length_m: 10.0         # [m] low-pass length of κ̂ and θ̂_c: gyro noise 2e-3 rad/s gives
                                #   σ(κ̂) ≈ 4e-6 1/m at 30 m/s (1/R = 1e-3 at R = 1000 m); the lag
                                #   (≈ this length) matters only in transitions
  min_speed_mps: 2.0            # [m/s] below this κ̂ = −ψ̇/V is not formed (cells keep the last)
  window_m: 600.0               # [m] stretch of κ̂ compared with the database at each update: a
                                #   transition and curve body of the generated routes fit in it
  update_every_m: 25.0          # [m] distance between offset measurements
  max_offset_m: 60.0            # [m] searched offsets: twice the ±30 m of survey datum errors
  initial_offset_std_m: 30.0    # [m] prior 1σ of the offset before the first curve
  offset_drift_m2pm: 0.01       # [m²/m] random walk of the offset (odometry drift 0.5–2 %)
  min_curvature_per_m: 2.0e-4   # [1/m] a window needs a database curve sharper than R = 5000 m
  straight_curvature_per_m: 5.0e-5  # [1/m] |κ̂| below this (R > 20 km) counts as straight
  bias_memory_m: 200.0          # [m] memory of the accelerometer offset learnt on straights
  cant_reach_m: 300.0           # [m] a transition's cant ramp belongs to the largest database cant
                                #   within this distance (longer than any transition of the routes)
  offset_slew: 0.3              # [m/m] the offset in use follows the tracked one at most this fast
                                #   (a step would be a spike in dκ/dx, the yaw-moment input)
  aligned_offset_std_m: 2.0     # [m] radius scale and cant offset are learnt only once the offset's
                                #   1σ is below this (a ramp compared metres off biases both)
