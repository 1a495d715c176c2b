# Estimator accuracy set (rail_adhesion.evaluation.force_accuracy): Very Low, left-hand curve,
# R = 1200 m, cant 80 mm (theta_c = 0.0534 rad), V = 25.0 m/s: cant deficiency
# V^2/R - g theta_c = -0.003 m/s^2 (positive: deficiency),
# V_bal = 25.1 m/s; near balance, creep-only (§4.4 limit |a_nc| <= 0.07 Low / 0.018 Very Low m/s^2).
# 650 m straight lead-in (straight-track auto-zero of the sensor offsets over 550 m: its residual
# on the yaw deflection is ≈ rms(Δy_t)/L ≈ 5-8 µrad here, against 15-25 µrad over 200 m),
# 100 m transitions, 400 m curve body, 150 m straight run-out (1400 m). Low-level
# German alignment irregularity; Very Low adhesion over the whole route.
name: verylow_left_r1200_v25_balanced
seed: 19
speed_mps: 25.0
track:
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 100}
    - {kind: curve, length_m: 400, radius_m: 1200, cant_mm: 80, direction: left}
    - {kind: transition, length_m: 100}
    - {kind: straight, length_m: 150}
  irregularity: {kind: psd, level: low}
adhesion:
  default: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.0
