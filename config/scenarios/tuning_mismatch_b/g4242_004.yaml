# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 4
name: g4242_004
seed: 1442423622
speed_mps: 42.62
track:
  geo_origin:
    lat_deg: 55.40519
    lon_deg: -2.16277
    heading_deg: 353.0
  sections:
  - kind: straight
    length_m: 787.7
  - kind: transition
    length_m: 97.1
  - kind: curve
    length_m: 299.1
    radius_m: 2688.6
    cant_mm: 85.0
    direction: right
  - kind: transition
    length_m: 97.1
  - kind: straight
    length_m: 64.3
  - kind: transition
    length_m: 111.5
  - kind: curve
    length_m: 398.5
    radius_m: 2564.8
    cant_mm: 80.0
    direction: left
  - kind: transition
    length_m: 111.5
  - kind: straight
    length_m: 280.1
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 1528.1
    end_m: 1718.1
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.52
truth:
  vehicle: vehicles/g4242_004.yaml
  creep_coefficient_scale: 1.039
track_database:
  radius_scale: 1.06
  cant_offset_mm: 0.0
  chainage_offset_m: -6.9
positioning:
  odometry_scale_error: 0.0094
  gnss_noise_m: 2.05
