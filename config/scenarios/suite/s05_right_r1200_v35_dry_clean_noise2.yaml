# Detection suite (rail-adhesion evaluate): all Dry, high irregularity, doubled sensor noise.
# cant deficiency in the curve body: +0.367 m/s^2 (V^2/R - g h/1.5 m).
# 650 m straight lead-in: the straight-track auto-zero is calibrated after ~550 m; scoring starts there. Route length 1410 m.
name: s05_right_r1200_v35_dry_clean_noise2
seed: 105
speed_mps: 35.0
track:
  geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
  sections:
    - {kind: straight, length_m: 650}
    - {kind: transition, length_m: 80}
    - {kind: curve, length_m: 400, radius_m: 1200, cant_mm: 100, direction: right}
    - {kind: transition, length_m: 80}
    - {kind: straight, length_m: 200}
  irregularity: {kind: psd, level: high}
adhesion:
  default: dry
sensors:
  rate_hz: 500
  noise_scale: 2.0
