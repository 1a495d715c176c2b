# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 1
name: g719_001
seed: 1982527438
speed_mps: 37.8
track:
  geo_origin:
    lat_deg: 52.88915
    lon_deg: -1.94288
    heading_deg: 271.9
  sections:
  - kind: straight
    length_m: 738.8
  - kind: transition
    length_m: 98.6
  - kind: curve
    length_m: 243.9
    radius_m: 2249.8
    cant_mm: 65.0
    direction: left
  - kind: transition
    length_m: 98.6
  - kind: straight
    length_m: 218.0
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 0.64
truth:
  vehicle: vehicles/g719_001.yaml
  creep_coefficient_scale: 0.918
track_database:
  radius_scale: 1.036
  cant_offset_mm: -0.4
  chainage_offset_m: 8.4
positioning:
  odometry_scale_error: 0.0116
  gnss_noise_m: 3.0
