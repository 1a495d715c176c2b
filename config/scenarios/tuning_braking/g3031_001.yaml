# rail-adhesion generate-suite --seed 3031 --mismatch realistic --profile braking: scenario 1
name: g3031_001
seed: 783939534
speed_profile:
- chainage_m: 0
  speed_mps: 24.73
- chainage_m: 655.7
  speed_mps: 24.73
- chainage_m: 1000.1
  speed_mps: 11.0
track:
  geo_origin:
    lat_deg: 51.6439
    lon_deg: -2.61226
    heading_deg: 287.0
  sections:
  - kind: straight
    length_m: 696.0
  - kind: transition
    length_m: 46.1
  - kind: curve
    length_m: 254.6
    radius_m: 2682.8
    cant_mm: 30.0
    direction: right
  - kind: transition
    length_m: 46.1
  - kind: straight
    length_m: 46.1
  - kind: transition
    length_m: 61.1
  - kind: curve
    length_m: 307.4
    radius_m: 4316.0
    cant_mm: 20.0
    direction: left
  - kind: transition
    length_m: 61.1
  - kind: straight
    length_m: 290.8
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 731.5
    end_m: 872.2
    condition: very_low
  - start_m: 1004.0
    end_m: 1119.8
    condition: low
  - start_m: 1408.2
    end_m: 1501.3
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 0.75
truth:
  vehicle: vehicles/g3031_001.yaml
  creep_coefficient_scale: 0.851
track_database:
  radius_scale: 1.045
  cant_offset_mm: 0.5
  chainage_offset_m: -16.3
positioning:
  odometry_scale_error: 0.0108
  gnss_noise_m: 3.72
