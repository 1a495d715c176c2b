# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 47
name: g2026_047
seed: 635678190
speed_mps: 35.3
track:
  geo_origin:
    lat_deg: 50.37038
    lon_deg: -1.67437
    heading_deg: 212.0
  sections:
  - kind: straight
    length_m: 779.0
  - kind: transition
    length_m: 93.6
  - kind: curve
    length_m: 334.8
    radius_m: 1837.8
    cant_mm: 75.0
    direction: left
  - kind: transition
    length_m: 93.6
  - kind: straight
    length_m: 179.0
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 0.78
truth:
  vehicle: vehicles/g2026_047.yaml
  creep_coefficient_scale: 0.896
track_database:
  radius_scale: 0.999
  cant_offset_mm: 8.3
  chainage_offset_m: -12.6
positioning:
  odometry_scale_error: 0.0067
  gnss_noise_m: 3.84
