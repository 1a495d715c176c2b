# rail-adhesion generate-suite --seed 2027 --mismatch realistic --profile braking: scenario 6
name: g2027_006
seed: 607043395
speed_profile:
- chainage_m: 0
  speed_mps: 41.8
- chainage_m: 944.4
  speed_mps: 41.8
- chainage_m: 1262.8
  speed_mps: 33.72
track:
  geo_origin:
    lat_deg: 51.81094
    lon_deg: -1.3807
    heading_deg: 63.5
  sections:
  - kind: straight
    length_m: 727.3
  - kind: transition
    length_m: 99.4
  - kind: curve
    length_m: 177.6
    radius_m: 3284.5
    cant_mm: 40.0
    direction: left
  - kind: transition
    length_m: 99.4
  - kind: straight
    length_m: 179.1
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 0.51
truth:
  vehicle: vehicles/g2027_006.yaml
  creep_coefficient_scale: 0.938
track_database:
  radius_scale: 1.069
  cant_offset_mm: 10.1
  chainage_offset_m: 2.2
positioning:
  odometry_scale_error: 0.0092
  gnss_noise_m: 2.74
