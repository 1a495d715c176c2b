# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 2
name: g719_002
seed: 171564652
speed_mps: 52.48
track:
  geo_origin:
    lat_deg: 51.14351
    lon_deg: -1.34027
    heading_deg: 162.1
  sections:
  - kind: straight
    length_m: 724.7
  - kind: transition
    length_m: 99.9
  - kind: curve
    length_m: 231.9
    radius_m: 2668.6
    cant_mm: 120.0
    direction: left
  - kind: transition
    length_m: 99.9
  - kind: straight
    length_m: 76.1
  - kind: transition
    length_m: 141.7
  - kind: curve
    length_m: 233.3
    radius_m: 3385.8
    cant_mm: 105.0
    direction: left
  - kind: transition
    length_m: 141.7
  - kind: straight
    length_m: 214.7
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 912.8
    end_m: 1017.4
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.31
truth:
  vehicle: vehicles/g719_002.yaml
  creep_coefficient_scale: 0.967
track_database:
  radius_scale: 0.943
  cant_offset_mm: -6.5
  chainage_offset_m: 3.3
positioning:
  odometry_scale_error: 0.012
  gnss_noise_m: 2.96
