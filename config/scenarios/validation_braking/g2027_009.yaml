# rail-adhesion generate-suite --seed 2027 --mismatch realistic --profile braking: scenario 9
name: g2027_009
seed: 1121202366
speed_profile:
- chainage_m: 0
  speed_mps: 33.87
- chainage_m: 1817.0
  speed_mps: 33.87
- chainage_m: 2243.2
  speed_mps: 14.24
track:
  geo_origin:
    lat_deg: 50.30044
    lon_deg: -1.94984
    heading_deg: 255.7
  sections:
  - kind: straight
    length_m: 799.4
  - kind: transition
    length_m: 80.1
  - kind: curve
    length_m: 290.3
    radius_m: 588.7
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 80.1
  - kind: straight
    length_m: 72.2
  - kind: transition
    length_m: 88.2
  - kind: curve
    length_m: 211.7
    radius_m: 2983.0
    cant_mm: 35.0
    direction: left
  - kind: transition
    length_m: 88.2
  - kind: straight
    length_m: 66.1
  - kind: transition
    length_m: 60.7
  - kind: curve
    length_m: 343.9
    radius_m: 3895.0
    cant_mm: 30.0
    direction: left
  - kind: transition
    length_m: 60.7
  - kind: straight
    length_m: 286.4
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 0.55
truth:
  vehicle: vehicles/g2027_009.yaml
  creep_coefficient_scale: 1.035
track_database:
  radius_scale: 0.996
  cant_offset_mm: 8.0
  chainage_offset_m: -17.7
positioning:
  odometry_scale_error: 0.0095
  gnss_noise_m: 2.73
