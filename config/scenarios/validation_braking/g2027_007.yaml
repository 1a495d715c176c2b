# rail-adhesion generate-suite --seed 2027 --mismatch realistic --profile braking: scenario 7
name: g2027_007
seed: 209288152
speed_profile:
- chainage_m: 0
  speed_mps: 50.44
- chainage_m: 997.1
  speed_mps: 50.44
- chainage_m: 2285.6
  speed_mps: 28.18
track:
  geo_origin:
    lat_deg: 54.36147
    lon_deg: 0.81594
    heading_deg: 3.2
  sections:
  - kind: straight
    length_m: 699.2
  - kind: transition
    length_m: 84.8
  - kind: curve
    length_m: 360.1
    radius_m: 2120.3
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 84.8
  - kind: straight
    length_m: 46.1
  - kind: transition
    length_m: 106.1
  - kind: curve
    length_m: 325.9
    radius_m: 2609.4
    cant_mm: 120.0
    direction: right
  - kind: transition
    length_m: 106.1
  - kind: straight
    length_m: 60.9
  - kind: transition
    length_m: 115.9
  - kind: curve
    length_m: 184.5
    radius_m: 4202.8
    cant_mm: 55.0
    direction: left
  - kind: transition
    length_m: 115.9
  - kind: straight
    length_m: 215.2
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 0.82
truth:
  vehicle: vehicles/g2027_007.yaml
  creep_coefficient_scale: 1.046
track_database:
  radius_scale: 0.993
  cant_offset_mm: 4.0
  chainage_offset_m: -18.0
positioning:
  odometry_scale_error: 0.012
  gnss_noise_m: 3.41
