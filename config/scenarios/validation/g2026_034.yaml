# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 34
name: g2026_034
seed: 453644918
speed_mps: 29.78
track:
  geo_origin:
    lat_deg: 54.80562
    lon_deg: 0.16543
    heading_deg: 224.5
  sections:
  - kind: straight
    length_m: 749.2
  - kind: transition
    length_m: 51.3
  - kind: curve
    length_m: 184.4
    radius_m: 793.6
    cant_mm: 75.0
    direction: left
  - kind: transition
    length_m: 51.3
  - kind: straight
    length_m: 152.7
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 0.53
truth:
  vehicle: vehicles/g2026_034.yaml
  creep_coefficient_scale: 1.125
track_database:
  radius_scale: 0.928
  cant_offset_mm: -5.3
  chainage_offset_m: 18.8
positioning:
  odometry_scale_error: -0.0101
  gnss_noise_m: 3.7
