# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 53
name: g4242_053
seed: 748562784
speed_mps: 40.15
track:
  geo_origin:
    lat_deg: 50.43713
    lon_deg: 0.89146
    heading_deg: 344.0
  sections:
  - kind: straight
    length_m: 787.8
  - kind: transition
    length_m: 62.7
  - kind: curve
    length_m: 305.9
    radius_m: 4312.5
    cant_mm: 40.0
    direction: right
  - kind: transition
    length_m: 62.7
  - kind: straight
    length_m: 65.2
  - kind: transition
    length_m: 88.9
  - kind: curve
    length_m: 350.0
    radius_m: 1104.2
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 88.9
  - kind: straight
    length_m: 71.5
  - kind: transition
    length_m: 79.0
  - kind: curve
    length_m: 261.5
    radius_m: 833.9
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 79.0
  - kind: straight
    length_m: 274.9
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 1074.7
    end_m: 1163.6
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 0.82
truth:
  vehicle: vehicles/g4242_053.yaml
  creep_coefficient_scale: 1.096
track_database:
  radius_scale: 0.961
  cant_offset_mm: -11.8
  chainage_offset_m: 11.0
positioning:
  odometry_scale_error: -0.0149
  gnss_noise_m: 2.51
