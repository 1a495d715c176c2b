# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 52
name: g2026_052
seed: 744709342
speed_mps: 39.83
track:
  geo_origin:
    lat_deg: 51.18883
    lon_deg: -2.68574
    heading_deg: 103.3
  sections:
  - kind: straight
    length_m: 718.5
  - kind: transition
    length_m: 62.2
  - kind: curve
    length_m: 331.2
    radius_m: 1233.2
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 62.2
  - kind: straight
    length_m: 48.5
  - kind: transition
    length_m: 97.4
  - kind: curve
    length_m: 240.1
    radius_m: 2836.6
    cant_mm: 55.0
    direction: left
  - kind: transition
    length_m: 97.4
  - kind: straight
    length_m: 190.0
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 1.12
truth:
  vehicle: vehicles/g2026_052.yaml
  creep_coefficient_scale: 1.127
track_database:
  radius_scale: 1.058
  cant_offset_mm: 8.4
  chainage_offset_m: -13.3
positioning:
  odometry_scale_error: 0.0134
  gnss_noise_m: 3.36
