# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 4
name: g719_004
seed: 5869349
speed_mps: 42.66
track:
  geo_origin:
    lat_deg: 50.26508
    lon_deg: -1.41503
    heading_deg: 41.1
  sections:
  - kind: straight
    length_m: 691.2
  - kind: transition
    length_m: 114.6
  - kind: curve
    length_m: 226.3
    radius_m: 2033.6
    cant_mm: 85.0
    direction: right
  - kind: transition
    length_m: 114.6
  - kind: straight
    length_m: 220.6
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 793.1
    end_m: 855.0
    condition: very_low
  - start_m: 920.4
    end_m: 1026.3
    condition: very_low
  - start_m: 1093.4
    end_m: 1164.7
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 0.66
truth:
  vehicle: vehicles/g719_004.yaml
  creep_coefficient_scale: 1.184
track_database:
  radius_scale: 1.002
  cant_offset_mm: 6.4
  chainage_offset_m: -10.8
positioning:
  odometry_scale_error: 0.0128
  gnss_noise_m: 2.96
