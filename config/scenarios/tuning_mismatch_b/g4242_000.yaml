# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 0
name: g4242_000
seed: 1572200134
speed_mps: 46.29
track:
  geo_origin:
    lat_deg: 53.0713
    lon_deg: -0.7142
    heading_deg: 340.8
  sections:
  - kind: straight
    length_m: 750.7
  - kind: transition
    length_m: 81.9
  - kind: curve
    length_m: 261.1
    radius_m: 1384.4
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 81.9
  - kind: straight
    length_m: 264.0
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 1.86
truth:
  vehicle: vehicles/g4242_000.yaml
  creep_coefficient_scale: 1.085
track_database:
  radius_scale: 0.977
  cant_offset_mm: -6.7
  chainage_offset_m: 20.7
positioning:
  odometry_scale_error: 0.0132
  gnss_noise_m: 3.02
