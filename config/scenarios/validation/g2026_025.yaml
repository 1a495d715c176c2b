# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 25
name: g2026_025
seed: 2144588601
speed_mps: 28.13
track:
  geo_origin:
    lat_deg: 52.28618
    lon_deg: -2.2101
    heading_deg: 287.0
  sections:
  - kind: straight
    length_m: 726.5
  - kind: transition
    length_m: 46.6
  - kind: curve
    length_m: 345.9
    radius_m: 2967.1
    cant_mm: 30.0
    direction: left
  - kind: transition
    length_m: 46.6
  - kind: straight
    length_m: 70.3
  - kind: transition
    length_m: 54.3
  - kind: curve
    length_m: 233.0
    radius_m: 733.3
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 54.3
  - kind: straight
    length_m: 65.6
  - kind: transition
    length_m: 74.2
  - kind: curve
    length_m: 379.3
    radius_m: 591.1
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 74.2
  - kind: straight
    length_m: 292.5
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 961.8
    end_m: 1053.5
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.72
truth:
  vehicle: vehicles/g2026_025.yaml
  creep_coefficient_scale: 1.045
track_database:
  radius_scale: 0.964
  cant_offset_mm: -3.2
  chainage_offset_m: -10.9
positioning:
  odometry_scale_error: 0.011
  gnss_noise_m: 3.61
