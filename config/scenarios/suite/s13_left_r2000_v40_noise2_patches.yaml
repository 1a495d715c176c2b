# Detection suite (rail-adhesion evaluate): fast, large radius, doubled sensor noise: long Very Low in the curve body, Low on straight.
# cant deficiency in the curve body: +0.277 m/s^2 (V^2/R - g h/1.5 m).
# 650 m straight lead-in: the straight-track auto-zero is calibrated after ~550 m; scoring starts there. Route length 1460 m.
name: s13_left_r2000_v40_noise2_patches
seed: 113
speed_mps: 40.0
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 80}
    - {kind: curve, length_m: 450, radius_m: 2000, cant_mm: 80, direction: left}
    - {kind: transition, length_m: 80}
    - {kind: straight, length_m: 200}
  irregularity: {kind: psd, level: low}
adhesion:
  default: dry
  patches:
    - {start_m: 850, end_m: 1000, condition: very_low}
    - {start_m: 1300, end_m: 1330, condition: low}
sensors:
  rate_hz: 500
  noise_scale: 2.0
