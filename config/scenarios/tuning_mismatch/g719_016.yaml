# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 16
name: g719_016
seed: 1296066310
speed_mps: 23.08
track:
  geo_origin:
    lat_deg: 55.68711
    lon_deg: -0.84695
    heading_deg: 318.4
  sections:
  - kind: straight
    length_m: 780.7
  - kind: transition
    length_m: 42.2
  - kind: curve
    length_m: 202.1
    radius_m: 873.9
    cant_mm: 65.0
    direction: left
  - kind: transition
    length_m: 42.2
  - kind: straight
    length_m: 65.1
  - kind: transition
    length_m: 58.2
  - kind: curve
    length_m: 396.9
    radius_m: 1723.0
    cant_mm: 45.0
    direction: right
  - kind: transition
    length_m: 58.2
  - kind: straight
    length_m: 56.7
  - kind: transition
    length_m: 69.1
  - kind: curve
    length_m: 353.2
    radius_m: 1278.2
    cant_mm: 40.0
    direction: right
  - kind: transition
    length_m: 69.1
  - kind: straight
    length_m: 298.1
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 0.88
truth:
  vehicle: vehicles/g719_016.yaml
  creep_coefficient_scale: 0.871
track_database:
  radius_scale: 0.941
  cant_offset_mm: 11.7
  chainage_offset_m: 14.2
positioning:
  odometry_scale_error: -0.0051
  gnss_noise_m: 4.7
