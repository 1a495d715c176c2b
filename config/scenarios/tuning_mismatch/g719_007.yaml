# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 7
name: g719_007
seed: 1961143138
speed_mps: 37.77
track:
  geo_origin:
    lat_deg: 52.85692
    lon_deg: -1.98522
    heading_deg: 205.4
  sections:
  - kind: straight
    length_m: 691.9
  - kind: transition
    length_m: 76.8
  - kind: curve
    length_m: 360.5
    radius_m: 2056.4
    cant_mm: 75.0
    direction: right
  - kind: transition
    length_m: 76.8
  - kind: straight
    length_m: 56.0
  - kind: transition
    length_m: 62.4
  - kind: curve
    length_m: 279.9
    radius_m: 1004.9
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 62.4
  - kind: straight
    length_m: 55.7
  - kind: transition
    length_m: 111.9
  - kind: curve
    length_m: 281.8
    radius_m: 3128.7
    cant_mm: 60.0
    direction: right
  - kind: transition
    length_m: 111.9
  - kind: straight
    length_m: 277.3
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 873.8
    end_m: 928.5
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.21
truth:
  vehicle: vehicles/g719_007.yaml
  creep_coefficient_scale: 0.835
track_database:
  radius_scale: 0.995
  cant_offset_mm: -11.7
  chainage_offset_m: -19.9
positioning:
  odometry_scale_error: -0.0076
  gnss_noise_m: 3.32
