# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 1
name: g2026_001
seed: 1267116595
speed_mps: 34.61
track:
  geo_origin:
    lat_deg: 50.12903
    lon_deg: -2.05188
    heading_deg: 269.3
  sections:
  - kind: straight
    length_m: 785.4
  - kind: transition
    length_m: 89.9
  - kind: curve
    length_m: 239.8
    radius_m: 3143.7
    cant_mm: 40.0
    direction: right
  - kind: transition
    length_m: 89.9
  - kind: straight
    length_m: 58.0
  - kind: transition
    length_m: 82.0
  - kind: curve
    length_m: 373.2
    radius_m: 3190.4
    cant_mm: 45.0
    direction: left
  - kind: transition
    length_m: 82.0
  - kind: straight
    length_m: 61.9
  - kind: transition
    length_m: 74.4
  - kind: curve
    length_m: 185.8
    radius_m: 2455.2
    cant_mm: 65.0
    direction: left
  - kind: transition
    length_m: 74.4
  - kind: straight
    length_m: 196.2
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 1020.2
    end_m: 1058.7
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.22
truth:
  vehicle: vehicles/g2026_001.yaml
  creep_coefficient_scale: 1.152
track_database:
  radius_scale: 1.04
  cant_offset_mm: 1.6
  chainage_offset_m: 5.2
positioning:
  odometry_scale_error: 0.0139
  gnss_noise_m: 4.09
