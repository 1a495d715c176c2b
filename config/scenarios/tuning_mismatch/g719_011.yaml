# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 11
name: g719_011
seed: 1512293108
speed_mps: 34.89
track:
  geo_origin:
    lat_deg: 53.64712
    lon_deg: -2.46908
    heading_deg: 278.4
  sections:
  - kind: straight
    length_m: 738.5
  - kind: transition
    length_m: 102.8
  - kind: curve
    length_m: 312.1
    radius_m: 1733.6
    cant_mm: 105.0
    direction: right
  - kind: transition
    length_m: 102.8
  - kind: straight
    length_m: 60.3
  - kind: transition
    length_m: 53.6
  - kind: curve
    length_m: 292.2
    radius_m: 832.5
    cant_mm: 120.0
    direction: left
  - kind: transition
    length_m: 53.6
  - kind: straight
    length_m: 66.6
  - kind: transition
    length_m: 71.4
  - kind: curve
    length_m: 368.6
    radius_m: 2150.5
    cant_mm: 55.0
    direction: left
  - kind: transition
    length_m: 71.4
  - kind: straight
    length_m: 294.1
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 1504.2
    end_m: 1620.4
    condition: very_low
  - start_m: 2070.7
    end_m: 2263.6
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 0.65
truth:
  vehicle: vehicles/g719_011.yaml
  creep_coefficient_scale: 0.91
track_database:
  radius_scale: 1.022
  cant_offset_mm: -8.0
  chainage_offset_m: 14.9
positioning:
  odometry_scale_error: -0.0123
  gnss_noise_m: 2.97
