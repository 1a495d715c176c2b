# Sensor fault detection in front of the creep-force estimator (rail_adhesion/estimation/faults.py,
# docs/reliability.md). The estimator node declares these as its fault_detection.* parameters;
# the offline engine reads the same file, so both treat a faulty stream alike. Every key is
# required; unknown keys are rejected (the key is named). SI units.
estimator:
  ros__parameters:
    fault_detection:
      enabled: true             # false: every message goes to the filter unchecked
      gap_timeout_s: 0.25       # [s] a topic silent this long while the stream goes on is in a
                                #   gap (counted once per gap; the position is dead-reckoned)
      time_jump_s: 0.5          # [s] a stamp this much older than the newest seen restarts the
                                #   stream (bag loop, clock reset): the filter is reset
      restart_after_gap_s: 5.0  # [s] the whole stream silent this long (a forward jump) also
                                #   restarts the filter instead of predicting across the gap
      stuck_duration_s: 1.0     # [s] bit-identical readings for this long mark a sensor stuck
                                #   (its readings are dropped until they change); 0 = off, for
                                #   noise-free simulations
      stuck_min_samples: 20     # and for at least this many messages
      ranges:                   # [min, max] physical range of each reading; outside = dropped
        chainage_m: [-1000.0, 1.0e+7]       # odometry chainage [m]
        speed_mps: [0.0, 120.0]             # forward speed [m/s] (432 km/h)
        wheelset_gyro_radps: [-5.0, 5.0]    # wheelset yaw rate [rad/s] (a ±300 deg/s MEMS gyro)
        wheelset_accel_mps2: [-200.0, 200.0]  # axle-box lateral specific force [m/s^2] (~20 g)
        bogie_gyro_radps: [-5.0, 5.0]       # suspended-mass yaw rate [rad/s]
        bogie_accel_mps2: [-50.0, 50.0]     # suspended-mass lateral specific force [m/s^2]
        lateral_deflection_m: [-0.05, 0.05]   # primary suspension lateral deflection [m]
        yaw_deflection_rad: [-0.1, 0.1]     # primary suspension yaw deflection [rad]
