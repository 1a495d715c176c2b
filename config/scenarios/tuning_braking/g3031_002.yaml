# rail-adhesion generate-suite --seed 3031 --mismatch realistic --profile braking: scenario 2
name: g3031_002
seed: 2132513210
speed_profile:
- chainage_m: 0
  speed_mps: 32.61
- chainage_m: 1373.4
  speed_mps: 32.61
- chainage_m: 1576.6
  speed_mps: 26.24
track:
  geo_origin:
    lat_deg: 55.39827
    lon_deg: -1.43227
    heading_deg: 232.5
  sections:
  - kind: straight
    length_m: 772.1
  - kind: transition
    length_m: 93.1
  - kind: curve
    length_m: 399.4
    radius_m: 3528.4
    cant_mm: 40.0
    direction: left
  - kind: transition
    length_m: 93.1
  - kind: straight
    length_m: 238.9
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 687.6
    end_m: 783.3
    condition: very_low
  - start_m: 1447.9
    end_m: 1482.5
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.06
truth:
  vehicle: vehicles/g3031_002.yaml
  creep_coefficient_scale: 1.143
track_database:
  radius_scale: 0.961
  cant_offset_mm: -10.6
  chainage_offset_m: -22.2
positioning:
  odometry_scale_error: 0.0103
  gnss_noise_m: 4.51
