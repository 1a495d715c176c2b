# Estimator accuracy set (rail_adhesion.evaluation.force_accuracy): Wet, left-hand curve,
# R = 600 m, cant 100 mm (theta_c = 0.0667 rad), V = 25.0 m/s: cant deficiency
# V^2/R - g theta_c = +0.387 m/s^2 (positive: deficiency),
# V_bal = 19.8 m/s; normal running.
# 650 m straight lead-in (straight-track auto-zero of the sensor offsets over 550 m: its residual
# on the yaw deflection is ≈ rms(Δy_t)/L ≈ 5-8 µrad here, against 15-25 µrad over 200 m),
# 70 m transitions, 350 m curve body, 150 m straight run-out (1290 m). High-level
# German alignment irregularity; Wet adhesion over the whole route.
name: wet_left_r600_v25
seed: 14
speed_mps: 25.0
track:
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 70}
    - {kind: curve, length_m: 350, radius_m: 600, cant_mm: 100, direction: left}
    - {kind: transition, length_m: 70}
    - {kind: straight, length_m: 150}
  irregularity: {kind: psd, level: high}
adhesion:
  default: wet
sensors:
  rate_hz: 500
  noise_scale: 1.0
