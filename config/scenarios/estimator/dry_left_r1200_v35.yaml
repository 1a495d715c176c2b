# Estimator accuracy set (rail_adhesion.evaluation.force_accuracy): Dry, left-hand curve,
# R = 1200 m, cant 100 mm (theta_c = 0.0667 rad), V = 35.0 m/s: cant deficiency
# V^2/R - g theta_c = +0.366 m/s^2 (positive: deficiency),
# V_bal = 28.0 m/s; normal running.
# 650 m straight lead-in (straight-track auto-zero of the sensor offsets over 550 m: its residual
# on the yaw deflection is ≈ rms(Δy_t)/L ≈ 5-8 µrad here, against 15-25 µrad over 200 m),
# 100 m transitions, 400 m curve body, 150 m straight run-out (1400 m). High-level
# German alignment irregularity; Dry adhesion over the whole route.
name: dry_left_r1200_v35
seed: 12
speed_mps: 35.0
track:
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 100}
    - {kind: curve, length_m: 400, radius_m: 1200, cant_mm: 100, direction: left}
    - {kind: transition, length_m: 100}
    - {kind: straight, length_m: 150}
  irregularity: {kind: psd, level: high}
adhesion:
  default: dry
sensors:
  rate_hz: 500
  noise_scale: 1.0
