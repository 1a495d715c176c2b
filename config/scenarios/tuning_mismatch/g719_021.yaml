# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 21
name: g719_021
seed: 994088597
speed_mps: 38.45
track:
  geo_origin:
    lat_deg: 53.78802
    lon_deg: 0.58938
    heading_deg: 152.9
  sections:
  - kind: straight
    length_m: 747.6
  - kind: transition
    length_m: 97.6
  - kind: curve
    length_m: 310.1
    radius_m: 773.7
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 97.6
  - kind: straight
    length_m: 53.8
  - kind: transition
    length_m: 66.7
  - kind: curve
    length_m: 296.4
    radius_m: 4367.9
    cant_mm: 35.0
    direction: right
  - kind: transition
    length_m: 66.7
  - kind: straight
    length_m: 209.5
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 1425.0
    end_m: 1511.0
    condition: low
  - start_m: 1658.8
    end_m: 1698.4
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.32
truth:
  vehicle: vehicles/g719_021.yaml
  creep_coefficient_scale: 0.906
track_database:
  radius_scale: 0.983
  cant_offset_mm: 6.5
  chainage_offset_m: 12.3
positioning:
  odometry_scale_error: 0.0073
  gnss_noise_m: 2.04
