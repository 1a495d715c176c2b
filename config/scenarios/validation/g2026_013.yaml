# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 13
name: g2026_013
seed: 810853067
speed_mps: 35.85
track:
  geo_origin:
    lat_deg: 51.61015
    lon_deg: -0.24345
    heading_deg: 293.2
  sections:
  - kind: straight
    length_m: 727.6
  - kind: transition
    length_m: 67.6
  - kind: curve
    length_m: 332.0
    radius_m: 1178.1
    cant_mm: 70.0
    direction: right
  - kind: transition
    length_m: 67.6
  - kind: straight
    length_m: 68.5
  - kind: transition
    length_m: 55.9
  - kind: curve
    length_m: 212.5
    radius_m: 1387.7
    cant_mm: 110.0
    direction: left
  - kind: transition
    length_m: 55.9
  - kind: straight
    length_m: 262.7
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 989.1
    end_m: 1052.4
    condition: very_low
  - start_m: 1201.1
    end_m: 1381.4
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 0.97
truth:
  vehicle: vehicles/g2026_013.yaml
  creep_coefficient_scale: 1.043
track_database:
  radius_scale: 1.047
  cant_offset_mm: 4.9
  chainage_offset_m: -14.8
positioning:
  odometry_scale_error: -0.0104
  gnss_noise_m: 4.59
