# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 12
name: g719_012
seed: 2139173377
speed_mps: 41.55
track:
  geo_origin:
    lat_deg: 55.09653
    lon_deg: -1.77387
    heading_deg: 144.7
  sections:
  - kind: straight
    length_m: 664.2
  - kind: transition
    length_m: 102.4
  - kind: curve
    length_m: 191.8
    radius_m: 3235.7
    cant_mm: 70.0
    direction: right
  - kind: transition
    length_m: 102.4
  - kind: straight
    length_m: 44.2
  - kind: transition
    length_m: 85.7
  - kind: curve
    length_m: 393.9
    radius_m: 3722.2
    cant_mm: 30.0
    direction: left
  - kind: transition
    length_m: 85.7
  - kind: straight
    length_m: 52.5
  - kind: transition
    length_m: 93.6
  - kind: curve
    length_m: 161.6
    radius_m: 4570.7
    cant_mm: 30.0
    direction: right
  - kind: transition
    length_m: 93.6
  - kind: straight
    length_m: 159.9
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 2063.3
    end_m: 2207.8
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.87
truth:
  vehicle: vehicles/g719_012.yaml
  creep_coefficient_scale: 0.924
track_database:
  radius_scale: 1.041
  cant_offset_mm: -1.8
  chainage_offset_m: 9.2
positioning:
  odometry_scale_error: -0.014
  gnss_noise_m: 2.88
