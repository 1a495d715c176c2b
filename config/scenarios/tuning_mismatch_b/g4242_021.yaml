# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 21
name: g4242_021
seed: 1185184666
speed_mps: 16.35
track:
  geo_origin:
    lat_deg: 55.69383
    lon_deg: -2.47526
    heading_deg: 23.7
  sections:
  - kind: straight
    length_m: 750.6
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 325.1
    radius_m: 463.3
    cant_mm: 45.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 151.6
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 1159.8
    end_m: 1223.2
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.93
truth:
  vehicle: vehicles/g4242_021.yaml
  creep_coefficient_scale: 0.821
track_database:
  radius_scale: 0.979
  cant_offset_mm: 7.4
  chainage_offset_m: -22.0
positioning:
  odometry_scale_error: 0.006
  gnss_noise_m: 2.35
