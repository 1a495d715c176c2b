# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 8
name: g719_008
seed: 1160786381
speed_mps: 52.2
track:
  geo_origin:
    lat_deg: 50.83589
    lon_deg: -1.63296
    heading_deg: 345.1
  sections:
  - kind: straight
    length_m: 729.3
  - kind: transition
    length_m: 133.7
  - kind: curve
    length_m: 371.0
    radius_m: 2448.6
    cant_mm: 125.0
    direction: right
  - kind: transition
    length_m: 133.7
  - kind: straight
    length_m: 72.4
  - kind: transition
    length_m: 138.4
  - kind: curve
    length_m: 153.5
    radius_m: 2340.3
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 138.4
  - kind: straight
    length_m: 250.6
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 1.05
truth:
  vehicle: vehicles/g719_008.yaml
  creep_coefficient_scale: 0.896
track_database:
  radius_scale: 1.018
  cant_offset_mm: 1.9
  chainage_offset_m: -9.8
positioning:
  odometry_scale_error: 0.0087
  gnss_noise_m: 3.92
