# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 20
name: g719_020
seed: 50382144
speed_mps: 41.49
track:
  geo_origin:
    lat_deg: 52.34437
    lon_deg: -1.72506
    heading_deg: 260.4
  sections:
  - kind: straight
    length_m: 661.1
  - kind: transition
    length_m: 98.1
  - kind: curve
    length_m: 270.1
    radius_m: 1230.4
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 98.1
  - kind: straight
    length_m: 75.8
  - kind: transition
    length_m: 110.9
  - kind: curve
    length_m: 169.5
    radius_m: 1041.1
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 110.9
  - kind: straight
    length_m: 186.9
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 1.9
truth:
  vehicle: vehicles/g719_020.yaml
  creep_coefficient_scale: 0.895
track_database:
  radius_scale: 0.989
  cant_offset_mm: -3.4
  chainage_offset_m: 14.6
positioning:
  odometry_scale_error: -0.0081
  gnss_noise_m: 2.44
