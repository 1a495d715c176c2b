# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 16
name: g2026_016
seed: 987468166
speed_mps: 44.15
track:
  geo_origin:
    lat_deg: 54.62536
    lon_deg: 0.89476
    heading_deg: 304.7
  sections:
  - kind: straight
    length_m: 663.3
  - kind: transition
    length_m: 68.9
  - kind: curve
    length_m: 381.7
    radius_m: 1935.6
    cant_mm: 115.0
    direction: right
  - kind: transition
    length_m: 68.9
  - kind: straight
    length_m: 294.6
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 0.79
truth:
  vehicle: vehicles/g2026_016.yaml
  creep_coefficient_scale: 0.847
track_database:
  radius_scale: 0.95
  cant_offset_mm: 4.3
  chainage_offset_m: -14.0
positioning:
  odometry_scale_error: -0.005
  gnss_noise_m: 3.67
