# Creep-force estimator (rail_adhesion.estimation.estimator, docs/estimator.md §7): sampled-data
# Kalman–Bucy filter on the §7.2 augmented model x = [y, ẏ, ψ, ψ̇, y_s, ẏ_s, F_y, M_z], u = [a_nc,
# Vκ, d(Vκ)/dt]. ROS 2 parameter-file layout (node "estimator");
# rail_adhesion.estimation.estimator.load_estimator_config() reads the same file. Every key is
# required; unknown keys are rejected (the key is named). The paper's estimator settings are not
# available (docs/physics.md §6.1, docs/estimator.md §7.5): every number here is our default, with
# the reasoning given next to it. SI units.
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
    dt_relative_tolerance: 1.0e-3 # [-] reuse a cached Φ, Γ, Q_d while |Δt − Δt_cached| ≤
                                  #   tol·Δt_cached (A is speed-independent, so Δt is the only key).
                                  #   1e-3 keeps the propagation error far below the sensor noise; 0
                                  #   = exact always
    dt_cache_size: 32             # [-] number of distinct Δt kept (multi-rate/asynchronous sensors
                                  #   produce a few recurring intervals)
    max_predict_step_s: 0.05      # [s] longer gaps (dropouts) are propagated in equal sub-steps
    min_speed_mps: 0.5            # [m/s] creepage estimates (÷V) are NaN below this speed
    covariance_check_interval: 256  # [updates] P is symmetrised every update; every N updates its
                                  #   eigenvalues are checked and negative ones clipped (PSD guard)

    force_model:                  # model of each force state (rail_adhesion.estimation.model)
      lateral_force: integrated_random_walk  # random_walk: Ḟ = w_F (first order);
                                  #   integrated_random_walk: Ḟ = Ḟ_r + w_F, Ḟ_r = −β Ḟ_r + w_Ḟ (an
                                  #   internal rate state, not exported in `state`). F_y: the white
                                  #   part q_F of the random walk is kept and a first-order
                                  #   Gauss–Markov rate (β below) added: at 46-48 m/s on
                                  #   high-level irregularity the curve-body F_y is 4.1-4.5 kN
                                  #   rms, ≈ 2.5 kN of it at 2-5 Hz (the wheelset's kinematic
                                  #   oscillation, rate 63-68 kN/s rms), which the random walk
                                  #   alone followed ≈ 5 ms late
                                  #   (docs/estimator.md "Lateral force at high speed"): tuning
                                  #   suite s16 / s19 curve body 7.7 / 11.3 % → 3.8 / 3.3 %. With
                                  #   β = 0 (q_F 1e4) the step response overshot where the adhesion
                                  #   changes (a Low patch's end 21 m late, noise-free end-to-end
                                  #   detector test); β > 0 forgets the rate within 1/β
      yaw_moment: integrated_random_walk  # curve-body M_z error Dry/Wet 5.4-7.6 % (random walk)
                                  #   → 2.9-4.4 % with the intensities below
      lateral_rate_decay_per_s: 30.0  # [1/s] β of the F_y rate state (0: integrated random walk;
                                  #   > 0: the rate is first-order Gauss–Markov, coloured noise).
                                  #   30 rad/s ≈ 2π·4.8 Hz, the kinematic frequency
                                  #   (V/2π)·sqrt(λ/(a r0)) at 46 m/s: the rate is forgotten within
                                  #   ≈ 33 ms, so a step does not overshoot for long
      yaw_rate_decay_per_s: 0.0   # [1/s] β of the M_z rate state
      cant_deficiency_error: true # true: a random-walk state δa = a_nc − a_nc(track input) that
                                  #   enters where a_nc does (docs/estimator.md §7.2 "Cant
                                  #   deficiency error"); a wrong cant or radius then moves δa,
                                  #   not F_y and y. false: the track's a_nc is taken as exact

    gating:                       # innovation χ² gate and divergence reset (robustness)
      enabled: true
      nis_threshold: 37.33        # [-] refuse a scalar update with NIS ν²/S above this: the
                                  #   1 − 1e-9 quantile of χ²(1 dof) (6.1σ); counted in
                                  #   rejected_updates. The 99.99 % quantile (15.14) refused
                                  #   20-3400 updates per scenario (irregularity, flange hits)
                                  #   and raised Dry curve-body F_y error 2.1 → 8.4 %
      max_consecutive_rejections: 10  # [updates] after that many refused updates in a row on one
                                  #   block (20 ms at 500 Hz) its next update is applied ungated:
                                  #   the gate must not lock the filter out after a genuine jump
                                  #   (flange contact, which F_y absorbs)
      divergence_window_updates: 2500  # [updates] window of the mean-NIS divergence test (≈ 1 s)
      divergence_nis_ratio: 10.0  # [-] reset when the window's mean NIS per update, each clipped
                                  #   at nis_threshold (a refused update counts as nis_threshold),
                                  #   exceeds this (expectation ≈ 1; the clipping keeps single
                                  #   outliers such as flange impacts from resetting the filter)
      divergence_std_factor: 20.0  # [-] reset when a force std exceeds this × its initial_std
                                  #   (covariance blow-up; a 20 s sensor dropout stays below)

    response_bank:                # dynamic-response likelihood bank
                                  #   (rail_adhesion.estimation.response_bank): one steady-state
                                  #   Kalman filter per distinct preset slope ratio (k_A + k_S)/2 on
                                  #   the §4.3 linear model with linear creep; its per-sample
                                  #   innovation log-likelihoods are published with every estimate
                                  #   and give the detector Dry/Wet vs Low/Very Low from the raw
                                  #   readings (no errors-in-variables, §8.4)
      enabled: true               # needs all five blocks z1-z5 enabled at one rate; off otherwise
      irregularity_level: low     # German-spectrum level of the y_t shaping filter (§5.3): low or
                                  #   high. The unit does not know the track's level; low is the
                                  #   well-maintained main line (measured: dry windows on high-level
                                  #   track still favour the dry slope)
      lateral_accel_m2ps3: 1.0e-3 # [(m/s²)²/Hz] unmodelled wheelset lateral acceleration (spin,
                                  #   profile and load-transfer terms the linear model leaves out).
                                  #   Tuned on the suite's s01, s02, s04, s07 (truth known): 1e-2
                                  #   gave 9 % of Wet windows at 22 m/s favouring Low, 1e-3 2 %,
                                  #   with every Low/Very Low window of s01 and s07 still favouring
                                  #   Low; 1e-4 lost Low windows on the noisier s02
      yaw_accel_rad2ps3: 1.0e-2   # [(rad/s²)²/Hz] unmodelled wheelset yaw acceleration (same runs)
      residual_force_n2ps: 1.0e+2 # [N²/s] random walk of the residual lateral force F_r: absorbs
                                  #   the quasi-static misfit (steady-curving saturation, offsets
                                  #   left by the auto-zero) within ~10 s so that the likelihood
                                  #   rests on the dynamic response, which the slope changes
      residual_moment_n2m2ps: 1.0e+2  # [N² m²/s] random walk of the residual yaw moment M_r
      settle_s: 0.5               # [s] no likelihood for this long after a (re)start (the
                                  #   filters' initial transient; the slowest pole is ~0.1 s)
      speed_relative_tolerance: 0.02  # [-] rebuild the bank (DARE per hypothesis) when the speed
                                  #   leaves ±2 % of the speed it was built for; built models are
                                  #   cached (32 speeds)
      operating_creepage: 5.0e-4  # [-] each hypothesis uses its preset's tangent slope dF/ds / f11
                                  #   at this longitudinal creepage (response_bank.
                                  #   tangent_slope_ratio): the irregularity-driven s_x on straight
                                  #   Dry track is 2.5-6e-4 rms (suite, truth), where Low and Very
                                  #   Low are already saturating (tangent 0.19 / 0.10 against
                                  #   (k_A+k_S)/2 = 0.4 / 0.2). 0 = the small-creepage ratios

    process_noise:                # intensities of the white noises w in ẋ = Ax + Bu + Gw
      lateral_force_n2ps: 2.3e+6  # q_F [N²/s], random walk of F_y. Method above gives 7.7e+4 for
                                  #   ω ≈ 150 rad/s; first simulator pass (default scenario without
                                  #   the patch, biases removed) favoured ×30 (ω ≈ 800 rad/s):
                                  #   RMS error 11 % → 1.7 % (straight) / 3.6 % (curve body) of
                                  #   |F_y|; ×0.1 (2.3e5) raised Dry/Wet F_y 1.5-3.6 % → 4.8-10.2 %
                                  #   (lag)
      yaw_moment_n2m2ps: 1.0e+5   # q_M [N² m²/s], white part of Ṁ_z. Error spectra
                                  #   (docs/estimator.md): with the previous q_M = 1.75e7 (random
                                  #   walk ≈ 1/ω² up to the gyro's Nyquist) ≈ 215 of the ≈ 240-350 N
                                  #   m RMS M_z error lay in 30-250 Hz, where the truth has no
                                  #   content: gyro and yaw- deflection noise let through. q_M
                                  #   1.75e7 / 1e6 / 1e5 at q_Ṁ 1e11 on four runs (Dry R600 22 m/s,
                                  #   Wet R1200 22, Low R800 25, Dry R1200 35): Dry/Wet curve body
                                  #   4.3-6.3 / 3.9-5.0 / 3.8-4.9 %; 1e4 gives the 1e5 figures on
                                  #   the whole set (q_Ṁ 3e10)
      lateral_accel_m2ps3: 0.0    # [(m/s²)²/s] optional model-error noise on ÿ   (row 1)
      yaw_accel_rad2ps3: 0.0      # [(rad/s²)²/s] optional model-error noise on ψ̈ (row 3)
      mass_accel_m2ps3: 0.0       # [(m/s²)²/s] optional model-error noise on ÿ_s (row 5); raise it
                                  #   on real data (car-body roll, §7.3), 0 for the model truth
      lateral_force_rate_n2ps3: 1.0e+11  # q_Ḟ [N²/s³], drives the F_y rate state (used only by an
                                  #   integrated_random_walk lateral_force; must then be > 0). Rate
                                  #   std sqrt(q_Ḟ/2β) = 41 kN/s, between the irregularity-driven
                                  #   rates at 21 m/s (11 kN/s) and 47 m/s (63-68 kN/s). Tuning
                                  #   suite s16 / s17 / s19 curve body F_y with q_F 2.3e5: q_Ḟ 1e11
                                  #   4.4 / 6.1 / 3.4 %, 3e11 4.0 / 6.3 / 3.3 %; with q_F 2.3e6 and
                                  #   1e11 3.8 / 6.3 / 3.3 % (kept: the white part unchanged)
      yaw_moment_rate_n2m2ps3: 3.0e+10  # q_Ṁ [N² m²/s³], drives the M_z rate state; start value
                                  #   ≈ 2σ_Ṁ²ω_b = 1e11 (σ_Ṁ ≈ 2π·3 Hz·2.9 kN m, the irregularity
                                  #   yaw moment, ω_b ≈ 20 rad/s). Same four runs, q_M 1e5: q_Ṁ 1e12
                                  #   / 3e11 / 1e11 / 3e10 / 1e10 / 3e9 → worst Dry/Wet curve body
                                  #   8.6 / 6.4 / 4.9 / 4.4 / 5.3 / 7.1 % (the 35 m/s Dry run lags
                                  #   below 3e10), Low 20.4 / 15.0 / 11.4 / 8.7 / 7.3 / 6.9 %. Whole
                                  #   set, q_Ṁ 5e10 / 3e10 / 2e10: worst Dry/Wet 4.5 / 4.4 / 4.6 %,
                                  #   worst balanced Low/Very Low 22.5 / 21.2 / 20.4 %: 3e10 kept
      cant_deficiency_error_m2ps5: 1.0e-7  # [(m/s²)²/s] random walk of δa (used only with
                                  #   force_model.cant_deficiency_error). Tuning set
                                  #   config/scenarios/tuning_mismatch/ (24 runs), curve-body F_y
                                  #   median 20.0 % without the state; 1e-4 / 1e-6 / 1e-7 → 9.7 /
                                  #   9.9 / 11.9 %, false alarms 21 / 18 / 15 (15 without). Above
                                  #   1e-7 the near-balance Low patch of tests/test_detector.py
                                  #   (earlier contact) ends 22-46 m late: 1e-7 kept

    initial_std:                  # P0 = diag(std²); x̂0 = 0 (§7.4). Large on the forces
      lateral_m: 5.0e-3           # [m]
      lateral_rate_mps: 5.0e-2    # [m/s]
      yaw_rad: 1.0e-3             # [rad]
      yaw_rate_radps: 1.0e-2      # [rad/s]
      mass_lateral_m: 5.0e-3      # [m]
      mass_lateral_rate_mps: 5.0e-2  # [m/s]
      lateral_force_n: 5.0e+3      # [N]   ≈ m_t·0.4 m/s², above a curving F_y of ≈ 3.8 kN
      yaw_moment_nm: 5.0e+3        # [N m] above a curving M_z of ≈ 3.3 kN m
      lateral_force_rate_nps: 1.0e+5  # [N/s] rate states (integrated_random_walk only):
      yaw_moment_rate_nmps: 1.0e+5    #   ≈ 1 kN × 2π·15 Hz, the irregularity-driven rates
      cant_deficiency_error_mps2: 0.3  # [m/s²] δa (cant_deficiency_error only): ±20 mm of cant
                                  #   and ±10 % of radius at a_nc ≈ 1 m/s² are ≈ 0.2 m/s². At the
                                  #   start only: a divergence reset keeps δa and its variance
                                  #   (re-installed, it opened false alarms after patches: tuning
                                  #   suite s16, docs/detection.md "False alarms with the
                                  #   cant-deficiency error state δa")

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

    calibration:                  # straight-track auto-zero of sensor offsets
                                  #   (rail_adhesion.estimation.calibration). On straight track away
                                  #   from curves/transitions the true means of the zeroed readings
                                  #   are ≈ 0 (a_nc = 0, zero-mean irregularity response): each
                                  #   offset is the running distance-weighted mean there, subtracted
                                  #   from every reading. Residual: the irregularity response
                                  #   averaged over the calibration length (yaw deflection ≈ Δy_t/L)
                                  #   + noise/sqrt(n)
      enabled: true
      margin_m: 50.0              # [m] distance kept from any curve/transition: the wheelset
                                  #   modes decay in < 0.4 s (§4.4), i.e. < 15 m at 35 m/s
      min_length_m: 500.0         # [m] averaging length before estimates are flagged calibrated;
                                  #   the yaw-deflection residual rms(Δy_t)/L of the German spectrum
                                  #   (§5.3) is 15 / 25 µrad (low / high level) over 200 m and
                                  #   4.5 / 7.7 µrad over 600 m, i.e. 65-110 N m of M_z (×1.45e7)
      memory_length_m: 0.0        # [m] exponential forgetting length of the mean (0: cumulative,
                                  #   right for constant offsets; a few km to follow slow drift)
      max_gap_s: 0.05             # [s] a longer gap between readings of a sensor adds no weight
      sensors: [wheelset_gyro, wheelset_accelerometer, bogie_accelerometer,
                suspension_lateral_deflection, suspension_yaw_deflection]
