# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 20
name: g2026_020
seed: 1279387157
speed_mps: 42.76
track:
  geo_origin:
    lat_deg: 50.85639
    lon_deg: -2.2334
    heading_deg: 25.3
  sections:
  - kind: straight
    length_m: 782.0
  - kind: transition
    length_m: 81.5
  - kind: curve
    length_m: 375.6
    radius_m: 2755.3
    cant_mm: 65.0
    direction: left
  - kind: transition
    length_m: 81.5
  - kind: straight
    length_m: 67.1
  - kind: transition
    length_m: 78.9
  - kind: curve
    length_m: 361.7
    radius_m: 1068.5
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 78.9
  - kind: straight
    length_m: 70.4
  - kind: transition
    length_m: 111.2
  - kind: curve
    length_m: 153.3
    radius_m: 1715.9
    cant_mm: 100.0
    direction: right
  - kind: transition
    length_m: 111.2
  - kind: straight
    length_m: 288.8
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 0.71
truth:
  vehicle: vehicles/g2026_020.yaml
  creep_coefficient_scale: 0.94
track_database:
  radius_scale: 0.96
  cant_offset_mm: -11.8
  chainage_offset_m: 10.0
positioning:
  odometry_scale_error: 0.0054
  gnss_noise_m: 2.89
