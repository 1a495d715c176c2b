# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 13
name: g4242_013
seed: 785616702
speed_mps: 41.76
track:
  geo_origin:
    lat_deg: 50.39832
    lon_deg: -3.80245
    heading_deg: 342.0
  sections:
  - kind: straight
    length_m: 763.5
  - kind: transition
    length_m: 84.0
  - kind: curve
    length_m: 310.2
    radius_m: 3485.2
    cant_mm: 30.0
    direction: left
  - kind: transition
    length_m: 84.0
  - kind: straight
    length_m: 65.5
  - kind: transition
    length_m: 87.1
  - kind: curve
    length_m: 361.3
    radius_m: 1526.8
    cant_mm: 95.0
    direction: right
  - kind: transition
    length_m: 87.1
  - kind: straight
    length_m: 47.1
  - kind: transition
    length_m: 123.2
  - kind: curve
    length_m: 357.9
    radius_m: 1002.6
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 123.2
  - kind: straight
    length_m: 165.8
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 734.2
    end_m: 797.8
    condition: very_low
  - start_m: 1170.2
    end_m: 1291.4
    condition: very_low
  - start_m: 1930.3
    end_m: 1964.7
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.91
truth:
  vehicle: vehicles/g4242_013.yaml
  creep_coefficient_scale: 1.102
track_database:
  radius_scale: 0.961
  cant_offset_mm: -1.5
  chainage_offset_m: 21.8
positioning:
  odometry_scale_error: 0.0111
  gnss_noise_m: 2.34
