# rail-adhesion generate-suite --seed 2027 --mismatch realistic --profile braking: scenario 13
name: g2027_013
seed: 1230674719
speed_profile:
- chainage_m: 0
  speed_mps: 33.98
- chainage_m: 866.9
  speed_mps: 33.98
- chainage_m: 1267.8
  speed_mps: 15.96
track:
  geo_origin:
    lat_deg: 51.31454
    lon_deg: -2.21713
    heading_deg: 68.3
  sections:
  - kind: straight
    length_m: 793.3
  - kind: transition
    length_m: 76.3
  - kind: curve
    length_m: 150.0
    radius_m: 1380.3
    cant_mm: 55.0
    direction: left
  - kind: transition
    length_m: 76.3
  - kind: straight
    length_m: 191.9
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 1.76
truth:
  vehicle: vehicles/g2027_013.yaml
  creep_coefficient_scale: 0.979
track_database:
  radius_scale: 1.053
  cant_offset_mm: 10.6
  chainage_offset_m: 5.3
positioning:
  odometry_scale_error: 0.0147
  gnss_noise_m: 5.0
