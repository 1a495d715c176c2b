# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 49
name: g2026_049
seed: 1727315445
speed_mps: 42.96
track:
  geo_origin:
    lat_deg: 51.72566
    lon_deg: -3.46923
    heading_deg: 241.9
  sections:
  - kind: straight
    length_m: 788.3
  - kind: transition
    length_m: 77.2
  - kind: curve
    length_m: 276.2
    radius_m: 3513.1
    cant_mm: 55.0
    direction: right
  - kind: transition
    length_m: 77.2
  - kind: straight
    length_m: 48.7
  - kind: transition
    length_m: 76.0
  - kind: curve
    length_m: 325.5
    radius_m: 1121.4
    cant_mm: 135.0
    direction: left
  - kind: transition
    length_m: 76.0
  - kind: straight
    length_m: 287.6
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 825.4
    end_m: 896.7
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.77
truth:
  vehicle: vehicles/g2026_049.yaml
  creep_coefficient_scale: 1.026
track_database:
  radius_scale: 1.077
  cant_offset_mm: 1.7
  chainage_offset_m: -15.2
positioning:
  odometry_scale_error: -0.0117
  gnss_noise_m: 3.13
