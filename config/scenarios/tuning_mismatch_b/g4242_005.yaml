# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 5
name: g4242_005
seed: 449203193
speed_mps: 19.9
track:
  geo_origin:
    lat_deg: 51.64996
    lon_deg: 0.65118
    heading_deg: 46.6
  sections:
  - kind: straight
    length_m: 724.3
  - kind: transition
    length_m: 49.5
  - kind: curve
    length_m: 368.0
    radius_m: 2625.2
    cant_mm: 20.0
    direction: right
  - kind: transition
    length_m: 49.5
  - kind: straight
    length_m: 42.9
  - kind: transition
    length_m: 41.8
  - kind: curve
    length_m: 322.7
    radius_m: 779.3
    cant_mm: 50.0
    direction: right
  - kind: transition
    length_m: 41.8
  - kind: straight
    length_m: 238.9
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 1484.1
    end_m: 1599.3
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.27
truth:
  vehicle: vehicles/g4242_005.yaml
  creep_coefficient_scale: 1.107
track_database:
  radius_scale: 0.943
  cant_offset_mm: 4.7
  chainage_offset_m: 16.4
positioning:
  odometry_scale_error: 0.0054
  gnss_noise_m: 4.54
