# rail-adhesion generate-suite --seed 3031 --mismatch realistic --profile braking: scenario 3
name: g3031_003
seed: 414867145
speed_profile:
- chainage_m: 0
  speed_mps: 33.83
- chainage_m: 1093.6
  speed_mps: 33.83
- chainage_m: 1392.4
  speed_mps: 21.36
track:
  geo_origin:
    lat_deg: 55.81768
    lon_deg: -1.46272
    heading_deg: 264.3
  sections:
  - kind: straight
    length_m: 745.5
  - kind: transition
    length_m: 84.1
  - kind: curve
    length_m: 289.2
    radius_m: 4215.6
    cant_mm: 35.0
    direction: left
  - kind: transition
    length_m: 84.1
  - kind: straight
    length_m: 209.5
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 1.47
truth:
  vehicle: vehicles/g3031_003.yaml
  creep_coefficient_scale: 1.081
track_database:
  radius_scale: 1.02
  cant_offset_mm: -9.0
  chainage_offset_m: 21.6
positioning:
  odometry_scale_error: -0.0119
  gnss_noise_m: 2.86
