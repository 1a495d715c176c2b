# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 45
name: g2026_045
seed: 1687701161
speed_mps: 32.38
track:
  geo_origin:
    lat_deg: 53.36483
    lon_deg: -1.09557
    heading_deg: 20.0
  sections:
  - kind: straight
    length_m: 743.1
  - kind: transition
    length_m: 96.8
  - kind: curve
    length_m: 187.0
    radius_m: 892.3
    cant_mm: 75.0
    direction: left
  - kind: transition
    length_m: 96.8
  - kind: straight
    length_m: 57.6
  - kind: transition
    length_m: 63.1
  - kind: curve
    length_m: 312.4
    radius_m: 632.5
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 63.1
  - kind: straight
    length_m: 281.5
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 831.5
    end_m: 960.8
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.44
truth:
  vehicle: vehicles/g2026_045.yaml
  creep_coefficient_scale: 0.867
track_database:
  radius_scale: 0.985
  cant_offset_mm: 5.8
  chainage_offset_m: -13.1
positioning:
  odometry_scale_error: -0.0074
  gnss_noise_m: 3.52
