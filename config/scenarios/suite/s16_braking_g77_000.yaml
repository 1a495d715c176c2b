# Detection suite (tuning): rail-adhesion generate-suite --seed 77 --mismatch none --profile braking, scenario 0 (a service brake through the first patch, docs/detection.md "Generated suites").
name: s16_braking_g77_000
seed: 1566670791
speed_profile:
- chainage_m: 0
  speed_mps: 46.44
- chainage_m: 825.7
  speed_mps: 46.44
- chainage_m: 1410.8
  speed_mps: 32.21
track:
  geo_origin:
    lat_deg: 53.62385
    lon_deg: -3.34626
    heading_deg: 129.5
  sections:
  - kind: straight
    length_m: 732.7
  - kind: transition
    length_m: 93.0
  - kind: curve
    length_m: 243.4
    radius_m: 2858.8
    cant_mm: 50.0
    direction: left
  - kind: transition
    length_m: 93.0
  - kind: straight
    length_m: 268.7
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 858.5
    end_m: 907.6
    condition: low
  - start_m: 1269.3
    end_m: 1318.3
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.08
