# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 23
name: g4242_023
seed: 2124092972
speed_mps: 30.28
track:
  geo_origin:
    lat_deg: 54.80327
    lon_deg: -2.27531
    heading_deg: 265.6
  sections:
  - kind: straight
    length_m: 656.3
  - kind: transition
    length_m: 75.9
  - kind: curve
    length_m: 383.6
    radius_m: 630.0
    cant_mm: 95.0
    direction: right
  - kind: transition
    length_m: 75.9
  - kind: straight
    length_m: 67.9
  - kind: transition
    length_m: 65.0
  - kind: curve
    length_m: 372.1
    radius_m: 4550.3
    cant_mm: 20.0
    direction: right
  - kind: transition
    length_m: 65.0
  - kind: straight
    length_m: 56.4
  - kind: transition
    length_m: 75.6
  - kind: curve
    length_m: 275.2
    radius_m: 867.2
    cant_mm: 140.0
    direction: left
  - kind: transition
    length_m: 75.6
  - kind: straight
    length_m: 283.7
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 1.99
truth:
  vehicle: vehicles/g4242_023.yaml
  creep_coefficient_scale: 0.854
track_database:
  radius_scale: 0.936
  cant_offset_mm: -7.7
  chainage_offset_m: -16.6
positioning:
  odometry_scale_error: -0.009
  gnss_noise_m: 3.38
