# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 22
name: g2026_022
seed: 1718058881
speed_mps: 19.58
track:
  geo_origin:
    lat_deg: 50.74798
    lon_deg: -3.29295
    heading_deg: 17.0
  sections:
  - kind: straight
    length_m: 694.8
  - kind: transition
    length_m: 46.2
  - kind: curve
    length_m: 269.8
    radius_m: 1663.5
    cant_mm: 35.0
    direction: right
  - kind: transition
    length_m: 46.2
  - kind: straight
    length_m: 58.4
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 185.0
    radius_m: 2969.3
    cant_mm: 10.0
    direction: right
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 40.3
  - kind: transition
    length_m: 41.7
  - kind: curve
    length_m: 387.9
    radius_m: 313.7
    cant_mm: 130.0
    direction: left
  - kind: transition
    length_m: 41.7
  - kind: straight
    length_m: 259.6
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 808.6
    end_m: 874.4
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.81
truth:
  vehicle: vehicles/g2026_022.yaml
  creep_coefficient_scale: 0.945
track_database:
  radius_scale: 1.08
  cant_offset_mm: -2.0
  chainage_offset_m: 23.9
positioning:
  odometry_scale_error: -0.0068
  gnss_noise_m: 3.74
