# Creep-force estimator (rail_adhesion.estimator, domain.md §7): sampled-data Kalman–Bucy filter
# on the §7.2 augmented model x = [y, ẏ, ψ, ψ̇, y_s, ẏ_s, F_y, M_z], u = [a_nc, Vκ, d(Vκ)/dt].
# ROS 2 parameter-file layout (node "estimator"); rail_adhesion.estimator.load_estimator_config()
# reads the same file. Every key is required; unknown keys are rejected (the key is named).
# The paper's estimator settings are not available (domain.md §6.1, §7.5): every number here is
# our default, with the reasoning given next to it. SI units.
#
# TUNING METHOD (§7.5 bandwidth reasoning)
#   * Measurement intensities R_v come from the sensor noise: R_v = σ²·Δt_s = white_std²/rate_hz
#     (σ = per-sample white std at the sample interval Δt_s = 1/rate_hz). The discrete update
#     uses R_d = R_v/Δt_s. Values below equal config/sensors.yaml (white_std at 500 Hz).
#   * A random walk observed directly under intensity r has bandwidth ω ≈ sqrt(q/r); observed
#     through one integrator (M_z via the yaw-rate gyro: ψ̈ = M_z/I_w + ...) the closed loop is
#     second order with ω ≈ (q/r)^(1/4). Referred to the forces:
#       F_y via the wheelset accelerometer (ÿ = F_y/m_w + ...):  r_F = m_w² R_v,acc   → q_F = ω² r_F
#       M_z via the wheelset gyro:                                r_M = I_w² R_v,gyro → q_M = ω⁴ r_M
#   * ω must exceed V/L_t (≈ 0.5 rad/s at 30 m/s, 60 m transitions) to follow quasi-static
#     curving forces, and the wheelset modes of A (72.9 and 109.6 rad/s with the §6.3 defaults)
#     if the dynamic, irregularity-driven creep forces (the creep-damping parts −(2f22/V)ẏ,
#     −(2a²f11/V)ψ̇) are to be tracked. Default target ω ≈ 150 rad/s:
#       q_F = 150² · 1650² · (0.025²/500) = 7.7e+4 N²/s
#       q_M = 150⁴ · 1200² · (0.002²/500) = 5.8e+6 N²m²/s
#     Lower q for smoother, slower force estimates; raise it if the estimates lag the truth in
#     transitions. Final values are set on simulator runs (per-segment RMS error, §9.2).
#   * The pseudo-measurement (z6) is a bias-type prior, not a sensor: keep its bandwidth
#     sqrt((q_F/K_gy²)/R_v,pseudo) low; with the values below it is ≈ 95 rad/s (retune later).

estimator:
  ros__parameters:
    mode: sampled_data            # sampled_data: full covariance recursion (Φ, Γ, Van Loan Q_d,
                                  #   §7.5b), exact for any (asynchronous) sample times;
                                  # steady_state: CARE gain (§7.5a) for the enabled sensors at their
                                  #   configured rates, constant covariance; cheaper, but only
                                  #   right for the configured rates and a complete sensor set
    backend: numpy                # numpy: lean path (default, fast); filterpy: the same cycle on
                                  #   filterpy.kalman.KalmanFilter (reference; Joseph update)
    use_curve_inputs: true        # true: κ, θ_c, dκ/dx from the track at the chainage (needed,
                                  #   §7.3 "Why R is required"); false: straight-track estimator
                                  #   (κ = θ_c = 0), biased in curves by ≈ m_t a_nc
    accel_roll_term: true         # z2 = ÿ − a_nc + gφ with φ = (dφ/dy)·y (true; §7.3 sensor model)
                                  #   or z2 = ÿ − a_nc (false). The term is ≈ 12 N of F_y in steady
                                  #   curving; it also pulls ŷ from the accelerometer's DC level
    bias_robust_observability: true  # observability test assumes an unknown constant bias on each
                                  #   accelerometer, so the gφ term does not count as a measurement
                                  #   of y (it would "observe" mode (ii) only through the DC level)
    dt_relative_tolerance: 1.0e-3 # [-] reuse a cached Φ, Γ, Q_d while |Δt − Δt_cached| ≤ tol·Δt_cached
                                  #   (A is speed-independent, so Δt is the only key). 1e-3 keeps the
                                  #   propagation error far below the sensor noise; 0 = exact always
    dt_cache_size: 32             # [-] number of distinct Δt kept (multi-rate/asynchronous sensors
                                  #   produce a few recurring intervals)
    max_predict_step_s: 0.05      # [s] longer gaps (dropouts) are propagated in equal sub-steps
    min_speed_mps: 0.5            # [m/s] creepage estimates (÷V) are NaN below this speed
    covariance_check_interval: 256  # [updates] P is symmetrised every update; every N updates its
                                  #   eigenvalues are checked and negative ones clipped (PSD guard)

    process_noise:                # intensities of the white noises w in ẋ = Ax + Bu + Gw
      lateral_force_n2ps: 2.3e+6  # q_F [N²/s], random walk of F_y. Method above gives 7.7e+4 for
                                  #   ω ≈ 150 rad/s; first simulator pass (default scenario without
                                  #   the patch, biases removed) favoured ×30 (ω ≈ 800 rad/s):
                                  #   RMS error 11 % → 1.7 % (straight) / 3.6 % (curve body) of |F_y|
      yaw_moment_n2m2ps: 1.75e+7  # q_M [N² m²/s], random walk of M_z; method: 5.8e+6 (ω ≈ 150 rad/s);
                                  #   ×3 (ω ≈ 200 rad/s) gave 9.7 % RMS of |M_z| (×1: 11.6 %,
                                  #   ×100: 18.6 %, noise-dominated)
      lateral_accel_m2ps3: 0.0    # [(m/s²)²/s] optional model-error noise on ÿ   (row 1)
      yaw_accel_rad2ps3: 0.0      # [(rad/s²)²/s] optional model-error noise on ψ̈ (row 3)
      mass_accel_m2ps3: 0.0       # [(m/s²)²/s] optional model-error noise on ÿ_s (row 5); raise it
                                  #   on real data (car-body roll, §7.3), 0 for the model truth

    initial_std:                  # P0 = diag(std²); x̂0 = 0 (§7.4). Large on the forces
      lateral_m: 5.0e-3           # [m]
      lateral_rate_mps: 5.0e-2    # [m/s]
      yaw_rad: 1.0e-3             # [rad]
      yaw_rate_radps: 1.0e-2      # [rad/s]
      mass_lateral_m: 5.0e-3      # [m]
      mass_lateral_rate_mps: 5.0e-2  # [m/s]
      lateral_force_n: 5.0e+3      # [N]   ≈ m_t·0.4 m/s², above a curving F_y of ≈ 3.8 kN
      yaw_moment_nm: 5.0e+3        # [N m] above a curving M_z of ≈ 3.3 kN m

    sensors:                      # §7.3 blocks; white_std per sample at rate_hz [sensor unit];
                                  # R_v = white_std²/rate_hz unless noise_intensity > 0 [unit² s]
      wheelset_gyro:              # z1 = ψ̇ − Vκ cos θ_c [rad/s]
        enabled: true
        white_std: 2.0e-3         # config/sensors.yaml (0.11 deg/s at 500 Hz)
        rate_hz: 500.0
        noise_intensity: 0.0
      wheelset_accelerometer:     # z2 = ÿ − a_nc (+ gφ) [m/s²]
        enabled: true
        white_std: 2.5e-2         # config/sensors.yaml (2.5 mg at 500 Hz)
        rate_hz: 500.0
        noise_intensity: 0.0
      bogie_accelerometer:        # z3 = ÿ_s − a_nc [m/s²]
        enabled: true
        white_std: 2.5e-2
        rate_hz: 500.0
        noise_intensity: 0.0
      suspension_lateral_deflection:  # z4 = y − y_s [m]
        enabled: true
        white_std: 2.0e-5         # 20 µm LVDT
        rate_hz: 500.0
        noise_intensity: 0.0
      suspension_yaw_deflection:  # z5 = ψ [rad] (removes unobservable mode (i), §7.3)
        enabled: true
        white_std: 1.0e-5
        rate_hz: 500.0
        noise_intensity: 0.0
      lateral_pseudo:             # z6: y ≈ a r0 κ/λ (pure-rolling line), applied by the estimator
        enabled: true             #   itself at rate_hz; removes unobservable mode (ii), §7.3
        white_std: 5.0e-3         # [m] deliberately large: y* − y0 ≈ 0.8 mm in steady curving and
                                  #   several mm under irregularity; the error enters F_y only as
                                  #   K_gy·δy (≈ 22 N per mm)
        rate_hz: 50.0
        noise_intensity: 0.0
