# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 8
name: g2026_008
seed: 138781865
speed_mps: 29.44
track:
  geo_origin:
    lat_deg: 54.96494
    lon_deg: -2.69055
    heading_deg: 120.2
  sections:
  - kind: straight
    length_m: 793.8
  - kind: transition
    length_m: 68.2
  - kind: curve
    length_m: 275.4
    radius_m: 4218.4
    cant_mm: 20.0
    direction: left
  - kind: transition
    length_m: 68.2
  - kind: straight
    length_m: 42.4
  - kind: transition
    length_m: 56.2
  - kind: curve
    length_m: 200.3
    radius_m: 772.4
    cant_mm: 140.0
    direction: right
  - kind: transition
    length_m: 56.2
  - kind: straight
    length_m: 260.3
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 1.18
truth:
  vehicle: vehicles/g2026_008.yaml
  creep_coefficient_scale: 0.944
track_database:
  radius_scale: 0.94
  cant_offset_mm: -7.0
  chainage_offset_m: -7.5
positioning:
  odometry_scale_error: 0.0082
  gnss_noise_m: 3.42
