# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 55
name: g4242_055
seed: 379651651
speed_mps: 19.88
track:
  geo_origin:
    lat_deg: 51.17475
    lon_deg: -0.82597
    heading_deg: 26.3
  sections:
  - kind: straight
    length_m: 771.5
  - kind: transition
    length_m: 43.3
  - kind: curve
    length_m: 328.3
    radius_m: 1983.6
    cant_mm: 15.0
    direction: left
  - kind: transition
    length_m: 43.3
  - kind: straight
    length_m: 67.9
  - kind: transition
    length_m: 42.3
  - kind: curve
    length_m: 306.6
    radius_m: 339.5
    cant_mm: 125.0
    direction: right
  - kind: transition
    length_m: 42.3
  - kind: straight
    length_m: 212.8
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 0.96
truth:
  vehicle: vehicles/g4242_055.yaml
  creep_coefficient_scale: 1.056
track_database:
  radius_scale: 0.955
  cant_offset_mm: 8.4
  chainage_offset_m: 18.0
positioning:
  odometry_scale_error: -0.0082
  gnss_noise_m: 4.82
