# Detection suite (tuning): rail-adhesion generate-suite --seed 77 --mismatch none --profile braking, scenario 3 (a service brake through the first patch, docs/detection.md "Generated suites").
name: s19_braking_g77_003
seed: 1018803381
speed_profile:
- chainage_m: 0
  speed_mps: 47.52
- chainage_m: 1359.4
  speed_mps: 47.52
- chainage_m: 2112.3
  speed_mps: 23.08
track:
  geo_origin:
    lat_deg: 53.17132
    lon_deg: -0.4426
    heading_deg: 176.7
  sections:
  - kind: straight
    length_m: 664.5
  - kind: transition
    length_m: 135.5
  - kind: curve
    length_m: 377.2
    radius_m: 4314.1
    cant_mm: 50.0
    direction: left
  - kind: transition
    length_m: 135.5
  - kind: straight
    length_m: 79.2
  - kind: transition
    length_m: 106.8
  - kind: curve
    length_m: 335.9
    radius_m: 2734.4
    cant_mm: 95.0
    direction: right
  - kind: transition
    length_m: 106.8
  - kind: straight
    length_m: 41.6
  - kind: transition
    length_m: 106.7
  - kind: curve
    length_m: 343.7
    radius_m: 2649.1
    cant_mm: 90.0
    direction: left
  - kind: transition
    length_m: 106.7
  - kind: straight
    length_m: 276.6
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 1393.8
    end_m: 1446.6
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.66
