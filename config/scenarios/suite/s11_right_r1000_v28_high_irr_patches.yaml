# Detection suite (rail-adhesion evaluate): high irregularity: a 20 m Very Low patch in the curve body, Low in the run-out straight.
# cant deficiency in the curve body: +0.065 m/s^2 (V^2/R - g h/1.5 m).
# 650 m straight lead-in: the straight-track auto-zero is calibrated after ~550 m; scoring starts there. Route length 1510 m.
name: s11_right_r1000_v28_high_irr_patches
seed: 111
speed_mps: 28.0
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 80}
    - {kind: curve, length_m: 400, radius_m: 1000, cant_mm: 110, direction: right}
    - {kind: transition, length_m: 80}
    - {kind: straight, length_m: 300}
  irregularity: {kind: psd, level: high}
adhesion:
  default: dry
  patches:
    - {start_m: 900, end_m: 920, condition: very_low}
    - {start_m: 1250, end_m: 1350, condition: low}
sensors:
  rate_hz: 500
  noise_scale: 1.0
