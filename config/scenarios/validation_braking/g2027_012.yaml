# rail-adhesion generate-suite --seed 2027 --mismatch realistic --profile braking: scenario 12
name: g2027_012
seed: 1235630813
speed_profile:
- chainage_m: 0
  speed_mps: 34.58
- chainage_m: 1575.5
  speed_mps: 34.58
- chainage_m: 2229.3
  speed_mps: 12.9
track:
  geo_origin:
    lat_deg: 55.22783
    lon_deg: 0.98436
    heading_deg: 184.9
  sections:
  - kind: straight
    length_m: 790.4
  - kind: transition
    length_m: 66.6
  - kind: curve
    length_m: 359.6
    radius_m: 4452.7
    cant_mm: 35.0
    direction: right
  - kind: transition
    length_m: 66.6
  - kind: straight
    length_m: 64.4
  - kind: transition
    length_m: 75.8
  - kind: curve
    length_m: 367.4
    radius_m: 1528.9
    cant_mm: 95.0
    direction: right
  - kind: transition
    length_m: 75.8
  - kind: straight
    length_m: 59.9
  - kind: transition
    length_m: 73.5
  - kind: curve
    length_m: 267.2
    radius_m: 1285.1
    cant_mm: 80.0
    direction: left
  - kind: transition
    length_m: 73.5
  - kind: straight
    length_m: 263.1
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 1645.6
    end_m: 1772.0
    condition: very_low
  - start_m: 2069.8
    end_m: 2260.0
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 0.52
truth:
  vehicle: vehicles/g2027_012.yaml
  creep_coefficient_scale: 1.131
track_database:
  radius_scale: 0.921
  cant_offset_mm: -6.4
  chainage_offset_m: -2.4
positioning:
  odometry_scale_error: 0.0118
  gnss_noise_m: 2.37
