# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 28
name: g4242_028
seed: 1052712522
speed_mps: 17.59
track:
  geo_origin:
    lat_deg: 53.02057
    lon_deg: -3.32001
    heading_deg: 8.7
  sections:
  - kind: straight
    length_m: 709.5
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 198.7
    radius_m: 838.3
    cant_mm: 35.0
    direction: right
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 49.1
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 353.4
    radius_m: 2841.6
    cant_mm: 10.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 203.0
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 1092.9
    end_m: 1244.6
    condition: low
  - start_m: 1425.0
    end_m: 1618.7
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.45
truth:
  vehicle: vehicles/g4242_028.yaml
  creep_coefficient_scale: 0.953
track_database:
  radius_scale: 1.031
  cant_offset_mm: 10.2
  chainage_offset_m: 10.1
positioning:
  odometry_scale_error: 0.011
  gnss_noise_m: 2.88
