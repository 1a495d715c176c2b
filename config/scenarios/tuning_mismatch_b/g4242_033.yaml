# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 33
name: g4242_033
seed: 1620615563
speed_mps: 35.15
track:
  geo_origin:
    lat_deg: 52.76126
    lon_deg: -2.39404
    heading_deg: 78.8
  sections:
  - kind: straight
    length_m: 710.3
  - kind: transition
    length_m: 101.3
  - kind: curve
    length_m: 356.4
    radius_m: 1104.1
    cant_mm: 75.0
    direction: right
  - kind: transition
    length_m: 101.3
  - kind: straight
    length_m: 40.2
  - kind: transition
    length_m: 93.5
  - kind: curve
    length_m: 334.2
    radius_m: 890.0
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 93.5
  - kind: straight
    length_m: 269.0
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 776.0
    end_m: 824.8
    condition: very_low
  - start_m: 1817.2
    end_m: 1851.3
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.59
truth:
  vehicle: vehicles/g4242_033.yaml
  creep_coefficient_scale: 0.885
track_database:
  radius_scale: 1.014
  cant_offset_mm: 3.0
  chainage_offset_m: -16.5
positioning:
  odometry_scale_error: 0.0056
  gnss_noise_m: 2.99
