# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 31
name: g2026_031
seed: 635382681
speed_mps: 49.23
track:
  geo_origin:
    lat_deg: 50.55253
    lon_deg: -1.24232
    heading_deg: 32.6
  sections:
  - kind: straight
    length_m: 767.5
  - kind: transition
    length_m: 103.7
  - kind: curve
    length_m: 220.2
    radius_m: 3766.4
    cant_mm: 65.0
    direction: right
  - kind: transition
    length_m: 103.7
  - kind: straight
    length_m: 269.9
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 1.09
truth:
  vehicle: vehicles/g2026_031.yaml
  creep_coefficient_scale: 1.116
track_database:
  radius_scale: 1.042
  cant_offset_mm: -4.1
  chainage_offset_m: -12.2
positioning:
  odometry_scale_error: 0.0122
  gnss_noise_m: 2.89
