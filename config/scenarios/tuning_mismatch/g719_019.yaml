# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 19
name: g719_019
seed: 2038791044
speed_mps: 21.94
track:
  geo_origin:
    lat_deg: 54.80031
    lon_deg: 0.0094
    heading_deg: 248.3
  sections:
  - kind: straight
    length_m: 682.6
  - kind: transition
    length_m: 46.6
  - kind: curve
    length_m: 363.9
    radius_m: 2076.6
    cant_mm: 25.0
    direction: left
  - kind: transition
    length_m: 46.6
  - kind: straight
    length_m: 53.1
  - kind: transition
    length_m: 59.6
  - kind: curve
    length_m: 151.7
    radius_m: 483.1
    cant_mm: 90.0
    direction: left
  - kind: transition
    length_m: 59.6
  - kind: straight
    length_m: 64.4
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 323.9
    radius_m: 906.0
    cant_mm: 55.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 231.6
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 1046.7
    end_m: 1232.9
    condition: very_low
  - start_m: 1480.4
    end_m: 1670.7
    condition: low
  - start_m: 1756.7
    end_m: 1844.8
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.61
truth:
  vehicle: vehicles/g719_019.yaml
  creep_coefficient_scale: 0.994
track_database:
  radius_scale: 0.935
  cant_offset_mm: -0.4
  chainage_offset_m: -7.1
positioning:
  odometry_scale_error: 0.0083
  gnss_noise_m: 3.28
