# Detection suite (rail-adhesion evaluate): straight track only: the alignment irregularity is the only excitation (§8.4).
# 650 m straight lead-in: the straight-track auto-zero is calibrated after ~550 m; scoring starts there. Route length 1550 m.
name: s01_straight_dry_low_verylow
seed: 101
speed_mps: 30.0
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
  sections:
    - {kind: straight, length_m: 1550}
  irregularity: {kind: psd, level: low}
adhesion:
  default: dry
  patches:
    - {start_m: 800, end_m: 860, condition: low}
    - {start_m: 1100, end_m: 1200, condition: very_low}
    - {start_m: 1400, end_m: 1420, condition: low}
sensors:
  rate_hz: 500
  noise_scale: 1.0
