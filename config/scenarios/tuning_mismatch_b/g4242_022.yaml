# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 22
name: g4242_022
seed: 1943563625
speed_mps: 49.02
track:
  geo_origin:
    lat_deg: 54.22277
    lon_deg: 0.48488
    heading_deg: 4.0
  sections:
  - kind: straight
    length_m: 787.7
  - kind: transition
    length_m: 118.6
  - kind: curve
    length_m: 305.9
    radius_m: 3098.1
    cant_mm: 105.0
    direction: right
  - kind: transition
    length_m: 118.6
  - kind: straight
    length_m: 67.1
  - kind: transition
    length_m: 108.7
  - kind: curve
    length_m: 383.4
    radius_m: 4033.1
    cant_mm: 75.0
    direction: right
  - kind: transition
    length_m: 108.7
  - kind: straight
    length_m: 42.7
  - kind: transition
    length_m: 145.0
  - kind: curve
    length_m: 317.1
    radius_m: 2246.0
    cant_mm: 125.0
    direction: left
  - kind: transition
    length_m: 145.0
  - kind: straight
    length_m: 186.6
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 1120.7
    end_m: 1169.3
    condition: low
  - start_m: 2243.6
    end_m: 2441.8
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.91
truth:
  vehicle: vehicles/g4242_022.yaml
  creep_coefficient_scale: 0.862
track_database:
  radius_scale: 0.969
  cant_offset_mm: -1.2
  chainage_offset_m: -15.4
positioning:
  odometry_scale_error: -0.0086
  gnss_noise_m: 3.34
