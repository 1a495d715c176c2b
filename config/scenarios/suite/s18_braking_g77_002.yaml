# Detection suite (tuning): rail-adhesion generate-suite --seed 77 --mismatch none --profile braking, scenario 2 (a service brake through the first patch, docs/detection.md "Generated suites").
name: s18_braking_g77_002
seed: 660641817
speed_profile:
- chainage_m: 0
  speed_mps: 34.77
- chainage_m: 1063.9
  speed_mps: 34.77
- chainage_m: 1277.0
  speed_mps: 27.15
track:
  geo_origin:
    lat_deg: 50.07935
    lon_deg: 0.09875
    heading_deg: 230.4
  sections:
  - kind: straight
    length_m: 690.6
  - kind: transition
    length_m: 70.4
  - kind: curve
    length_m: 247.6
    radius_m: 1482.9
    cant_mm: 105.0
    direction: left
  - kind: transition
    length_m: 70.4
  - kind: straight
    length_m: 218.0
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 1098.9
    end_m: 1210.6
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.65
