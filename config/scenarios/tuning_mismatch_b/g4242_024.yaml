# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 24
name: g4242_024
seed: 1300751780
speed_mps: 54.65
track:
  geo_origin:
    lat_deg: 55.17469
    lon_deg: -1.96574
    heading_deg: 280.0
  sections:
  - kind: straight
    length_m: 681.8
  - kind: transition
    length_m: 94.8
  - kind: curve
    length_m: 205.3
    radius_m: 1525.8
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 94.8
  - kind: straight
    length_m: 42.9
  - kind: transition
    length_m: 149.5
  - kind: curve
    length_m: 158.0
    radius_m: 2709.1
    cant_mm: 70.0
    direction: left
  - kind: transition
    length_m: 149.5
  - kind: straight
    length_m: 68.6
  - kind: transition
    length_m: 88.2
  - kind: curve
    length_m: 249.4
    radius_m: 1638.3
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 88.2
  - kind: straight
    length_m: 252.1
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 867.1
    end_m: 942.0
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.2
truth:
  vehicle: vehicles/g4242_024.yaml
  creep_coefficient_scale: 0.998
track_database:
  radius_scale: 1.04
  cant_offset_mm: -6.0
  chainage_offset_m: 8.1
positioning:
  odometry_scale_error: 0.0065
  gnss_noise_m: 4.77
