# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 0
name: g2026_000
seed: 253438001
speed_mps: 22.16
track:
  geo_origin:
    lat_deg: 54.95537
    lon_deg: -1.7581
    heading_deg: 122.0
  sections:
  - kind: straight
    length_m: 746.0
  - kind: transition
    length_m: 45.6
  - kind: curve
    length_m: 376.3
    radius_m: 814.3
    cant_mm: 80.0
    direction: right
  - kind: transition
    length_m: 45.6
  - kind: straight
    length_m: 66.1
  - kind: transition
    length_m: 43.2
  - kind: curve
    length_m: 309.0
    radius_m: 4556.2
    cant_mm: 15.0
    direction: left
  - kind: transition
    length_m: 43.2
  - kind: straight
    length_m: 262.9
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 1180.0
    end_m: 1202.3
    condition: very_low
  - start_m: 1409.3
    end_m: 1506.9
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 0.79
truth:
  vehicle: vehicles/g2026_000.yaml
  creep_coefficient_scale: 1.038
track_database:
  radius_scale: 0.99
  cant_offset_mm: -4.8
  chainage_offset_m: -14.5
positioning:
  odometry_scale_error: -0.0137
  gnss_noise_m: 4.39
