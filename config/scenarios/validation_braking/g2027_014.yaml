# rail-adhesion generate-suite --seed 2027 --mismatch realistic --profile braking: scenario 14
name: g2027_014
seed: 32940498
speed_profile:
- chainage_m: 0
  speed_mps: 24.44
- chainage_m: 1031.5
  speed_mps: 24.44
- chainage_m: 1438.8
  speed_mps: 8.07
track:
  geo_origin:
    lat_deg: 50.94333
    lon_deg: -0.53146
    heading_deg: 62.5
  sections:
  - kind: straight
    length_m: 732.0
  - kind: transition
    length_m: 40.2
  - kind: curve
    length_m: 391.6
    radius_m: 410.3
    cant_mm: 110.0
    direction: left
  - kind: transition
    length_m: 40.2
  - kind: straight
    length_m: 57.7
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 195.3
    radius_m: 4899.5
    cant_mm: 10.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 245.9
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 1054.0
    end_m: 1102.7
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.06
truth:
  vehicle: vehicles/g2027_014.yaml
  creep_coefficient_scale: 0.933
track_database:
  radius_scale: 0.937
  cant_offset_mm: -7.2
  chainage_offset_m: 6.2
positioning:
  odometry_scale_error: -0.0139
  gnss_noise_m: 3.68
