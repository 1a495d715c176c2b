# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 13
name: g719_013
seed: 895688578
speed_mps: 35.0
track:
  geo_origin:
    lat_deg: 53.85802
    lon_deg: -3.43391
    heading_deg: 87.2
  sections:
  - kind: straight
    length_m: 732.9
  - kind: transition
    length_m: 66.7
  - kind: curve
    length_m: 333.7
    radius_m: 4681.7
    cant_mm: 25.0
    direction: left
  - kind: transition
    length_m: 66.7
  - kind: straight
    length_m: 61.1
  - kind: transition
    length_m: 99.1
  - kind: curve
    length_m: 290.6
    radius_m: 1049.1
    cant_mm: 140.0
    direction: left
  - kind: transition
    length_m: 99.1
  - kind: straight
    length_m: 288.2
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 1100.0
    end_m: 1148.0
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.4
truth:
  vehicle: vehicles/g719_013.yaml
  creep_coefficient_scale: 0.888
track_database:
  radius_scale: 1.042
  cant_offset_mm: 4.2
  chainage_offset_m: 22.5
positioning:
  odometry_scale_error: -0.0145
  gnss_noise_m: 2.22
