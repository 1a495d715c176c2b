# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 35
name: g4242_035
seed: 442053216
speed_mps: 24.86
track:
  geo_origin:
    lat_deg: 55.39676
    lon_deg: -0.9362
    heading_deg: 49.9
  sections:
  - kind: straight
    length_m: 729.5
  - kind: transition
    length_m: 70.1
  - kind: curve
    length_m: 168.0
    radius_m: 402.2
    cant_mm: 150.0
    direction: left
  - kind: transition
    length_m: 70.1
  - kind: straight
    length_m: 41.4
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 178.6
    radius_m: 1336.7
    cant_mm: 45.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 71.7
  - kind: transition
    length_m: 60.5
  - kind: curve
    length_m: 243.5
    radius_m: 677.4
    cant_mm: 120.0
    direction: left
  - kind: transition
    length_m: 60.5
  - kind: straight
    length_m: 197.1
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 906.3
    end_m: 936.7
    condition: low
  - start_m: 1263.8
    end_m: 1419.8
    condition: low
  - start_m: 1826.1
    end_m: 1896.4
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.84
truth:
  vehicle: vehicles/g4242_035.yaml
  creep_coefficient_scale: 0.939
track_database:
  radius_scale: 0.974
  cant_offset_mm: 0.6
  chainage_offset_m: -20.1
positioning:
  odometry_scale_error: -0.0093
  gnss_noise_m: 4.6
