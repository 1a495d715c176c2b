# Estimator accuracy set (rail_adhesion.evaluation.force_accuracy): Low, left-hand curve,
# R = 600 m, cant 125 mm (theta_c = 0.0834 rad), V = 22.0 m/s: cant deficiency
# V^2/R - g theta_c = -0.012 m/s^2 (positive: deficiency),
# V_bal = 22.2 m/s; near balance, creep-only (§4.4 limit |a_nc| <= 0.07 Low / 0.018 Very Low m/s^2).
# 650 m straight lead-in (straight-track auto-zero of the sensor offsets over 550 m: its residual
# on the yaw deflection is ≈ rms(Δy_t)/L ≈ 5-8 µrad here, against 15-25 µrad over 200 m),
# 70 m transitions, 300 m curve body, 150 m straight run-out (1240 m). High-level
# German alignment irregularity; Low adhesion over the whole route.
name: low_left_r600_v22_balanced
seed: 18
speed_mps: 22.0
track:
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 70}
    - {kind: curve, length_m: 300, radius_m: 600, cant_mm: 125, direction: left}
    - {kind: transition, length_m: 70}
    - {kind: straight, length_m: 150}
  irregularity: {kind: psd, level: high}
adhesion:
  default: low
sensors:
  rate_hz: 500
  noise_scale: 1.0
