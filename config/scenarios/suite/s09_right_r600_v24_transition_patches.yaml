# Detection suite (rail-adhesion evaluate): patches inside the entry and the exit transitions.
# cant deficiency in the curve body: +0.306 m/s^2 (V^2/R - g h/1.5 m).
# 650 m straight lead-in: the straight-track auto-zero is calibrated after ~550 m; scoring starts there. Route length 1300 m.
name: s09_right_r600_v24_transition_patches
seed: 109
speed_mps: 24.0
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 100}
    - {kind: curve, length_m: 250, radius_m: 600, cant_mm: 100, direction: right}
    - {kind: transition, length_m: 100}
    - {kind: straight, length_m: 200}
  irregularity: {kind: psd, level: low}
adhesion:
  default: dry
  patches:
    - {start_m: 680, end_m: 730, condition: low}
    - {start_m: 1000, end_m: 1080, condition: very_low}
sensors:
  rate_hz: 500
  noise_scale: 1.0
