# Estimator accuracy set (rail_adhesion.evaluation.force_accuracy): Wet, left-hand curve,
# R = 800 m, cant 130 mm (theta_c = 0.0868 rad), V = 32.0 m/s: cant deficiency
# V^2/R - g theta_c = +0.429 m/s^2 (positive: deficiency),
# V_bal = 26.1 m/s; normal running.
# 650 m straight lead-in (straight-track auto-zero of the sensor offsets over 550 m: its residual
# on the yaw deflection is ≈ rms(Δy_t)/L ≈ 5-8 µrad here, against 15-25 µrad over 200 m),
# 80 m transitions, 350 m curve body, 150 m straight run-out (1310 m). Low-level
# German alignment irregularity; Wet adhesion over the whole route.
name: wet_left_r800_v32
seed: 16
speed_mps: 32.0
track:
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 80}
    - {kind: curve, length_m: 350, radius_m: 800, cant_mm: 130, direction: left}
    - {kind: transition, length_m: 80}
    - {kind: straight, length_m: 150}
  irregularity: {kind: psd, level: low}
adhesion:
  default: wet
sensors:
  rate_hz: 500
  noise_scale: 1.0
