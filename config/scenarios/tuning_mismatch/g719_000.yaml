# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 0
name: g719_000
seed: 1956713801
speed_mps: 44.91
track:
  geo_origin:
    lat_deg: 53.4386
    lon_deg: -0.30357
    heading_deg: 163.7
  sections:
  - kind: straight
    length_m: 713.6
  - kind: transition
    length_m: 94.3
  - kind: curve
    length_m: 266.9
    radius_m: 3930.3
    cant_mm: 35.0
    direction: left
  - kind: transition
    length_m: 94.3
  - kind: straight
    length_m: 75.6
  - kind: transition
    length_m: 95.2
  - kind: curve
    length_m: 374.9
    radius_m: 1568.5
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 95.2
  - kind: straight
    length_m: 254.0
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 733.0
    end_m: 929.7
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.8
truth:
  vehicle: vehicles/g719_000.yaml
  creep_coefficient_scale: 0.964
track_database:
  radius_scale: 1.077
  cant_offset_mm: -1.6
  chainage_offset_m: 24.6
positioning:
  odometry_scale_error: -0.0092
  gnss_noise_m: 3.23
