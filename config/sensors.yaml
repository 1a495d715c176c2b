# Base sensor noise (before the scenario's sensors.noise_scale). Loaded by
# rail_adhesion.physics.vehicle.load_sensor_noise(). white_std is the per-sample standard deviation
# at reference_rate_hz (scale by sqrt(rate/reference) at other rates, i.e. a constant noise
# density); bias_std is the standard deviation of a constant bias drawn once per run.
#
# Basis: typical industrial MEMS IMU datasheet figures (gyro noise density ~0.008-0.015
# deg/s/sqrt(Hz), accelerometer ~100-200 ug/sqrt(Hz)), over a 250 Hz bandwidth at 500 Hz sampling,
# with biases as left after a standstill calibration; displacement transducers (LVDT/laser) of ~10
# um resolution; tacho/GNSS odometry. These are our defaults, not the paper's (its estimator
# settings are not available, docs/physics.md §6.1). Real axle-box accelerometers also see large
# high-frequency vibration from wheel/rail roughness, which is not modelled here: raise noise_scale
# for that.

reference_rate_hz: 500.0

load_weigh:                       # /vehicle/axle_load: air-spring pressure → axle load, as trains
                                  #   measure it for brake control (docs/estimator.md §7.10)
  relative_std: 0.03              # [-] 1 sigma of its error, drawn once per run (load-weigh
                                  #   systems are quoted at ±3–5 %)
  rate_hz: 1.0                    # [Hz] publication rate (the load changes only at stops)

sensors:
  wheelset_gyro:                  # yaw rate about the canted track normal (z1, §7.3)
    unit: rad/s
    white_std: 2.0e-3             # 0.011 deg/s/sqrt(Hz) * sqrt(250 Hz) = 0.11 deg/s
    bias_std: 1.0e-4              # residual after standstill calibration (~0.006 deg/s)
  wheelset_accelerometer:         # lateral specific force (z2)
    unit: m/s^2
    white_std: 2.5e-2             # 160 ug/sqrt(Hz) * sqrt(250 Hz) = 2.5 mg
    bias_std: 2.0e-2              # ~2 mg residual bias
  bogie_gyro:                     # yaw rate of the suspended mass
    unit: rad/s
    white_std: 2.0e-3
    bias_std: 1.0e-4
  bogie_accelerometer:            # lateral specific force of the suspended mass (z3)
    unit: m/s^2
    white_std: 2.5e-2
    bias_std: 2.0e-2
  suspension_lateral_deflection:  # y - y_s, LVDT across the primary suspension (z4)
    unit: m
    white_std: 2.0e-5             # 20 um
    bias_std: 5.0e-5              # 50 um mounting/zero offset
  suspension_yaw_deflection:      # psi, differential of two longitudinal transducers at +-b_1 (z5)
    unit: rad
    white_std: 1.0e-5             # ~10 um differential over 2 b_1 = 2 m, cf. the 1e-5 rad need of
                                  #   §7.3
    bias_std: 2.0e-5
  odometry_chainage:              # chainage from tacho, corrected at balises/GNSS
    unit: m
    white_std: 0.1
    bias_std: 1.0
  odometry_speed:                 # forward speed from tacho
    unit: m/s
    white_std: 0.05
    bias_std: 0.03                # ~0.1 % wheel-diameter error at 30 m/s
  # Longitudinal sensors, read only in runs with a speed_profile (docs/physics.md §4.6); optional
  # in a noise file (absent: noise-free).
  axle_tacho:                     # wheelset angular velocity from a toothed-wheel tachometer
    unit: rad/s
    white_std: 0.02               # ~0.03 % of 65 rad/s (30 m/s) per sample
    bias_std: 0.0                 # counts teeth: no offset
  reference_speed:                # ground speed from GNSS Doppler or radar, independent of the
                                  #   wheels
    unit: m/s
    white_std: 0.05               # 0.05 m/s per sample (GNSS Doppler ~0.03-0.1 m/s)
    bias_std: 0.02
