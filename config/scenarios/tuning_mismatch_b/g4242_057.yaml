# rail-adhesion generate-suite --seed 4242 --mismatch realistic: scenario 57
name: g4242_057
seed: 1557143267
speed_mps: 43.3
track:
  geo_origin:
    lat_deg: 53.2735
    lon_deg: -0.55592
    heading_deg: 281.1
  sections:
  - kind: straight
    length_m: 767.5
  - kind: transition
    length_m: 98.0
  - kind: curve
    length_m: 295.7
    radius_m: 3049.0
    cant_mm: 60.0
    direction: right
  - kind: transition
    length_m: 98.0
  - kind: straight
    length_m: 72.1
  - kind: transition
    length_m: 84.3
  - kind: curve
    length_m: 156.1
    radius_m: 1395.7
    cant_mm: 140.0
    direction: left
  - kind: transition
    length_m: 84.3
  - kind: straight
    length_m: 40.8
  - kind: transition
    length_m: 87.9
  - kind: curve
    length_m: 307.8
    radius_m: 3276.2
    cant_mm: 55.0
    direction: left
  - kind: transition
    length_m: 87.9
  - kind: straight
    length_m: 191.3
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 1447.9
    end_m: 1628.5
    condition: very_low
  - start_m: 1751.6
    end_m: 1816.1
    condition: low
  - start_m: 2320.0
    end_m: 2341.7
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.86
truth:
  vehicle: vehicles/g4242_057.yaml
  creep_coefficient_scale: 0.875
track_database:
  radius_scale: 0.956
  cant_offset_mm: 7.7
  chainage_offset_m: -15.0
positioning:
  odometry_scale_error: -0.0086
  gnss_noise_m: 3.17
