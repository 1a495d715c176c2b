# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 53
name: g2026_053
seed: 458555787
speed_mps: 22.52
track:
  geo_origin:
    lat_deg: 50.45624
    lon_deg: -3.46258
    heading_deg: 354.7
  sections:
  - kind: straight
    length_m: 764.9
  - kind: transition
    length_m: 53.4
  - kind: curve
    length_m: 340.2
    radius_m: 325.7
    cant_mm: 110.0
    direction: left
  - kind: transition
    length_m: 53.4
  - kind: straight
    length_m: 263.0
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 661.2
    end_m: 717.9
    condition: very_low
  - start_m: 1157.1
    end_m: 1208.7
    condition: very_low
  - start_m: 1315.2
    end_m: 1426.3
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.6
truth:
  vehicle: vehicles/g2026_053.yaml
  creep_coefficient_scale: 1.199
track_database:
  radius_scale: 1.069
  cant_offset_mm: -7.9
  chainage_offset_m: 7.7
positioning:
  odometry_scale_error: 0.0064
  gnss_noise_m: 3.9
