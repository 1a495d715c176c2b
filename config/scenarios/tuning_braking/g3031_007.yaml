# rail-adhesion generate-suite --seed 3031 --mismatch realistic --profile braking: scenario 7
name: g3031_007
seed: 2044347943
speed_profile:
- chainage_m: 0
  speed_mps: 37.06
- chainage_m: 1656.0
  speed_mps: 37.06
- chainage_m: 1958.2
  speed_mps: 26.03
track:
  geo_origin:
    lat_deg: 51.30211
    lon_deg: -3.24404
    heading_deg: 101.2
  sections:
  - kind: straight
    length_m: 728.0
  - kind: transition
    length_m: 56.6
  - kind: curve
    length_m: 322.9
    radius_m: 1711.6
    cant_mm: 65.0
    direction: right
  - kind: transition
    length_m: 56.6
  - kind: straight
    length_m: 79.3
  - kind: transition
    length_m: 57.2
  - kind: curve
    length_m: 338.8
    radius_m: 1184.1
    cant_mm: 110.0
    direction: right
  - kind: transition
    length_m: 57.2
  - kind: straight
    length_m: 281.6
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 1721.1
    end_m: 1877.1
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.4
truth:
  vehicle: vehicles/g3031_007.yaml
  creep_coefficient_scale: 1.057
track_database:
  radius_scale: 1.031
  cant_offset_mm: -9.7
  chainage_offset_m: 17.0
positioning:
  odometry_scale_error: 0.0136
  gnss_noise_m: 2.3
