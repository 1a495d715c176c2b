# Detection suite (tuning): rail-adhesion generate-suite --seed 77 --mismatch none --profile braking, scenario 1 (a service brake through the first patch, docs/detection.md "Generated suites").
name: s17_braking_g77_001
seed: 517755060
speed_profile:
- chainage_m: 0
  speed_mps: 21.32
- chainage_m: 1450.1
  speed_mps: 21.32
- chainage_m: 1651.4
  speed_mps: 0
  dwell_s: 26.8
- chainage_m: 1956.0
  speed_mps: 21.32
track:
  geo_origin:
    lat_deg: 53.05251
    lon_deg: -1.22507
    heading_deg: 72.2
  sections:
  - kind: straight
    length_m: 729.5
  - kind: transition
    length_m: 50.6
  - kind: curve
    length_m: 385.3
    radius_m: 982.8
    cant_mm: 50.0
    direction: right
  - kind: transition
    length_m: 50.6
  - kind: straight
    length_m: 52.8
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 247.2
    radius_m: 710.5
    cant_mm: 55.0
    direction: right
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 40.7
  - kind: transition
    length_m: 60.4
  - kind: curve
    length_m: 267.0
    radius_m: 1876.1
    cant_mm: 25.0
    direction: right
  - kind: transition
    length_m: 60.4
  - kind: straight
    length_m: 271.1
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 1488.8
    end_m: 1635.4
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.94
