# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 15
name: g4242_015
seed: 427216223
speed_mps: 35.35
track:
  geo_origin:
    lat_deg: 55.66202
    lon_deg: 0.17872
    heading_deg: 335.3
  sections:
  - kind: straight
    length_m: 744.5
  - kind: transition
    length_m: 75.5
  - kind: curve
    length_m: 322.0
    radius_m: 3044.5
    cant_mm: 30.0
    direction: right
  - kind: transition
    length_m: 75.5
  - kind: straight
    length_m: 46.1
  - kind: transition
    length_m: 96.6
  - kind: curve
    length_m: 193.7
    radius_m: 4759.5
    cant_mm: 35.0
    direction: right
  - kind: transition
    length_m: 96.6
  - kind: straight
    length_m: 289.2
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 964.6
    end_m: 1071.3
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.71
truth:
  vehicle: vehicles/g4242_015.yaml
  creep_coefficient_scale: 0.864
track_database:
  radius_scale: 0.991
  cant_offset_mm: -11.6
  chainage_offset_m: 10.8
positioning:
  odometry_scale_error: 0.0062
  gnss_noise_m: 3.71
