# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 29
name: g4242_029
seed: 1414307365
speed_mps: 43.98
track:
  geo_origin:
    lat_deg: 52.83614
    lon_deg: 0.48478
    heading_deg: 42.0
  sections:
  - kind: straight
    length_m: 795.2
  - kind: transition
    length_m: 67.9
  - kind: curve
    length_m: 325.2
    radius_m: 1252.5
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 67.9
  - kind: straight
    length_m: 49.0
  - kind: transition
    length_m: 110.1
  - kind: curve
    length_m: 272.1
    radius_m: 1396.0
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 110.1
  - kind: straight
    length_m: 246.8
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 1704.2
    end_m: 1837.2
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.9
truth:
  vehicle: vehicles/g4242_029.yaml
  creep_coefficient_scale: 1.139
track_database:
  radius_scale: 1.066
  cant_offset_mm: 11.3
  chainage_offset_m: 24.7
positioning:
  odometry_scale_error: -0.0077
  gnss_noise_m: 3.74
