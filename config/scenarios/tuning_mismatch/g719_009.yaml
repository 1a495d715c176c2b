# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 9
name: g719_009
seed: 1100750607
speed_mps: 38.61
track:
  geo_origin:
    lat_deg: 51.65703
    lon_deg: 0.17761
    heading_deg: 34.3
  sections:
  - kind: straight
    length_m: 776.1
  - kind: transition
    length_m: 79.1
  - kind: curve
    length_m: 174.8
    radius_m: 1442.9
    cant_mm: 115.0
    direction: right
  - kind: transition
    length_m: 79.1
  - kind: straight
    length_m: 69.1
  - kind: transition
    length_m: 71.1
  - kind: curve
    length_m: 366.3
    radius_m: 4757.5
    cant_mm: 40.0
    direction: left
  - kind: transition
    length_m: 71.1
  - kind: straight
    length_m: 74.4
  - kind: transition
    length_m: 107.7
  - kind: curve
    length_m: 260.2
    radius_m: 2245.1
    cant_mm: 80.0
    direction: left
  - kind: transition
    length_m: 107.7
  - kind: straight
    length_m: 209.4
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 1452.4
    end_m: 1592.3
    condition: low
  - start_m: 1839.8
    end_m: 2006.5
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.69
truth:
  vehicle: vehicles/g719_009.yaml
  creep_coefficient_scale: 0.979
track_database:
  radius_scale: 1.038
  cant_offset_mm: 5.0
  chainage_offset_m: 13.8
positioning:
  odometry_scale_error: -0.0116
  gnss_noise_m: 3.55
