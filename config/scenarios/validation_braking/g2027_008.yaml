# rail-adhesion generate-suite --seed 2027 --mismatch realistic --profile braking: scenario 8
name: g2027_008
seed: 1015338024
speed_profile:
- chainage_m: 0
  speed_mps: 28.72
- chainage_m: 714.0
  speed_mps: 28.72
- chainage_m: 1049.0
  speed_mps: 11.04
track:
  geo_origin:
    lat_deg: 51.23458
    lon_deg: -2.03085
    heading_deg: 7.4
  sections:
  - kind: straight
    length_m: 651.3
  - kind: transition
    length_m: 73.5
  - kind: curve
    length_m: 244.2
    radius_m: 521.5
    cant_mm: 140.0
    direction: right
  - kind: transition
    length_m: 73.5
  - kind: straight
    length_m: 195.9
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches: []
sensors:
  rate_hz: 500
  noise_scale: 0.74
truth:
  vehicle: vehicles/g2027_008.yaml
  creep_coefficient_scale: 1.127
track_database:
  radius_scale: 0.979
  cant_offset_mm: -9.4
  chainage_offset_m: 23.5
positioning:
  odometry_scale_error: 0.0067
  gnss_noise_m: 4.12
