# Estimator accuracy set (rail_adhesion.evaluation.force_accuracy): Wet, right-hand curve,
# R = 1200 m, cant 40 mm (theta_c = 0.0267 rad), V = 22.0 m/s: cant deficiency
# V^2/R - g theta_c = +0.142 m/s^2 (positive: deficiency),
# V_bal = 17.7 m/s; normal running.
# 650 m straight lead-in (straight-track auto-zero of the sensor offsets over 550 m: its residual
# on the yaw deflection is ≈ rms(Δy_t)/L ≈ 5-8 µrad here, against 15-25 µrad over 200 m),
# 60 m transitions, 300 m curve body, 150 m straight run-out (1220 m). Low-level
# German alignment irregularity; Wet adhesion over the whole route.
name: wet_right_r1200_v22
seed: 15
speed_mps: 22.0
track:
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 60}
    - {kind: curve, length_m: 300, radius_m: 1200, cant_mm: 40, direction: right}
    - {kind: transition, length_m: 60}
    - {kind: straight, length_m: 150}
  irregularity: {kind: psd, level: low}
adhesion:
  default: wet
sensors:
  rate_hz: 500
  noise_scale: 1.0
