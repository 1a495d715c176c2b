# rail-adhesion generate-suite --seed 3031 --mismatch realistic --profile braking: scenario 6
name: g3031_006
seed: 1497703047
speed_profile:
- chainage_m: 0
  speed_mps: 45.84
- chainage_m: 1867.7
  speed_mps: 45.84
- chainage_m: 2157.1
  speed_mps: 41.46
track:
  geo_origin:
    lat_deg: 54.47963
    lon_deg: -0.11269
    heading_deg: 212.0
  sections:
  - kind: straight
    length_m: 764.1
  - kind: transition
    length_m: 73.0
  - kind: curve
    length_m: 334.2
    radius_m: 4558.2
    cant_mm: 55.0
    direction: left
  - kind: transition
    length_m: 73.0
  - kind: straight
    length_m: 57.6
  - kind: transition
    length_m: 130.1
  - kind: curve
    length_m: 369.0
    radius_m: 1687.5
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 130.1
  - kind: straight
    length_m: 246.0
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 1906.2
    end_m: 1971.4
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.16
truth:
  vehicle: vehicles/g3031_006.yaml
  creep_coefficient_scale: 1.116
track_database:
  radius_scale: 0.958
  cant_offset_mm: 1.7
  chainage_offset_m: -17.5
positioning:
  odometry_scale_error: 0.009
  gnss_noise_m: 4.55
