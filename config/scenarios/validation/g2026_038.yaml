# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 38
name: g2026_038
seed: 2043275199
speed_mps: 50.92
track:
  geo_origin:
    lat_deg: 52.88833
    lon_deg: -2.97085
    heading_deg: 40.5
  sections:
  - kind: straight
    length_m: 711.7
  - kind: transition
    length_m: 110.2
  - kind: curve
    length_m: 194.7
    radius_m: 4884.4
    cant_mm: 80.0
    direction: right
  - kind: transition
    length_m: 110.2
  - kind: straight
    length_m: 56.9
  - kind: transition
    length_m: 83.5
  - kind: curve
    length_m: 377.3
    radius_m: 1680.5
    cant_mm: 135.0
    direction: right
  - kind: transition
    length_m: 83.5
  - kind: straight
    length_m: 233.8
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 0.78
truth:
  vehicle: vehicles/g2026_038.yaml
  creep_coefficient_scale: 0.999
track_database:
  radius_scale: 0.953
  cant_offset_mm: 2.2
  chainage_offset_m: 7.7
positioning:
  odometry_scale_error: 0.0114
  gnss_noise_m: 3.66
