# Detection suite (rail-adhesion evaluate): straight track, high irregularity, doubled sensor noise.
# 650 m straight lead-in: the straight-track auto-zero is calibrated after ~550 m; scoring starts there. Route length 1550 m.
name: s02_straight_wet_high_irr_noise2
seed: 102
speed_mps: 35.0
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
  sections:
    - {kind: straight, length_m: 1550}
  irregularity: {kind: psd, level: high}
adhesion:
  default: wet
  patches:
    - {start_m: 780, end_m: 810, condition: very_low}
    - {start_m: 1000, end_m: 1150, condition: low}
sensors:
  rate_hz: 500
  noise_scale: 2.0
