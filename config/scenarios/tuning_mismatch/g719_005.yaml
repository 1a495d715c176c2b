# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 5
name: g719_005
seed: 1135737797
speed_mps: 28.12
track:
  geo_origin:
    lat_deg: 53.04319
    lon_deg: -2.82265
    heading_deg: 109.0
  sections:
  - kind: straight
    length_m: 688.7
  - kind: transition
    length_m: 67.8
  - kind: curve
    length_m: 216.1
    radius_m: 847.1
    cant_mm: 135.0
    direction: left
  - kind: transition
    length_m: 67.8
  - kind: straight
    length_m: 226.1
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 948.9
    end_m: 979.9
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.48
truth:
  vehicle: vehicles/g719_005.yaml
  creep_coefficient_scale: 1.03
track_database:
  radius_scale: 1.021
  cant_offset_mm: 10.4
  chainage_offset_m: -8.1
positioning:
  odometry_scale_error: 0.0117
  gnss_noise_m: 4.62
