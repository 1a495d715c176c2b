# Detection suite (rail-adhesion evaluate): straight, all Dry, high irregularity.
# 650 m straight lead-in: the straight-track auto-zero is calibrated after ~550 m; scoring starts there. Route length 1450 m.
name: s06_straight_dry_clean_high_irr
seed: 106
speed_mps: 30.0
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
  sections:
    - {kind: straight, length_m: 1450}
  irregularity: {kind: psd, level: high}
adhesion:
  default: dry
sensors:
  rate_hz: 500
  noise_scale: 1.0
