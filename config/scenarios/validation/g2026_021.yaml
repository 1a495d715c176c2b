# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 21
name: g2026_021
seed: 1389345332
speed_mps: 29.82
track:
  geo_origin:
    lat_deg: 55.55297
    lon_deg: -2.45092
    heading_deg: 271.2
  sections:
  - kind: straight
    length_m: 770.9
  - kind: transition
    length_m: 79.1
  - kind: curve
    length_m: 247.6
    radius_m: 3957.5
    cant_mm: 30.0
    direction: right
  - kind: transition
    length_m: 79.1
  - kind: straight
    length_m: 45.5
  - kind: transition
    length_m: 66.9
  - kind: curve
    length_m: 218.2
    radius_m: 791.6
    cant_mm: 75.0
    direction: left
  - kind: transition
    length_m: 66.9
  - kind: straight
    length_m: 253.2
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 729.2
    end_m: 848.5
    condition: very_low
  - start_m: 908.9
    end_m: 939.6
    condition: low
  - start_m: 990.7
    end_m: 1062.3
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.51
truth:
  vehicle: vehicles/g2026_021.yaml
  creep_coefficient_scale: 1.016
track_database:
  radius_scale: 0.977
  cant_offset_mm: -8.9
  chainage_offset_m: 15.1
positioning:
  odometry_scale_error: 0.014
  gnss_noise_m: 4.56
