# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 52
name: g4242_052
seed: 1870012776
speed_mps: 32.16
track:
  geo_origin:
    lat_deg: 50.55268
    lon_deg: -0.96795
    heading_deg: 227.4
  sections:
  - kind: straight
    length_m: 710.5
  - kind: transition
    length_m: 53.0
  - kind: curve
    length_m: 229.5
    radius_m: 3557.9
    cant_mm: 25.0
    direction: right
  - kind: transition
    length_m: 53.0
  - kind: straight
    length_m: 60.3
  - kind: transition
    length_m: 58.3
  - kind: curve
    length_m: 217.4
    radius_m: 772.5
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 58.3
  - kind: straight
    length_m: 55.4
  - kind: transition
    length_m: 92.0
  - kind: curve
    length_m: 312.4
    radius_m: 823.8
    cant_mm: 85.0
    direction: left
  - kind: transition
    length_m: 92.0
  - kind: straight
    length_m: 154.7
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 1009.4
    end_m: 1165.0
    condition: low
  - start_m: 2004.7
    end_m: 2074.0
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.6
truth:
  vehicle: vehicles/g4242_052.yaml
  creep_coefficient_scale: 1.017
track_database:
  radius_scale: 0.957
  cant_offset_mm: 0.4
  chainage_offset_m: -7.8
positioning:
  odometry_scale_error: -0.0132
  gnss_noise_m: 4.86
