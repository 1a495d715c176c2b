# Estimator accuracy set (rail_adhesion.evaluation.force_accuracy): Very Low, right-hand curve,
# R = 800 m, cant 120 mm (theta_c = 0.0801 rad), V = 30.0 m/s: cant deficiency
# V^2/R - g theta_c = +0.339 m/s^2 (positive: deficiency),
# V_bal = 25.1 m/s; above the creep-only a_nc limit: flange contact expected (§4.4), reported separately.
# 650 m straight lead-in (straight-track auto-zero of the sensor offsets over 550 m: its residual
# on the yaw deflection is ≈ rms(Δy_t)/L ≈ 5-8 µrad here, against 15-25 µrad over 200 m),
# 80 m transitions, 300 m curve body, 150 m straight run-out (1260 m). Low-level
# German alignment irregularity; Very Low adhesion over the whole route.
name: verylow_right_r800_v30_flange
seed: 22
speed_mps: 30.0
track:
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 80}
    - {kind: curve, length_m: 300, radius_m: 800, cant_mm: 120, direction: right}
    - {kind: transition, length_m: 80}
    - {kind: straight, length_m: 150}
  irregularity: {kind: psd, level: low}
adhesion:
  default: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.0
