# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 3
name: g719_003
seed: 1754263250
speed_mps: 19.52
track:
  geo_origin:
    lat_deg: 54.64338
    lon_deg: -3.40029
    heading_deg: 227.8
  sections:
  - kind: straight
    length_m: 661.9
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 181.8
    radius_m: 446.0
    cant_mm: 60.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 75.3
  - kind: transition
    length_m: 55.2
  - kind: curve
    length_m: 316.9
    radius_m: 1775.4
    cant_mm: 25.0
    direction: left
  - kind: transition
    length_m: 55.2
  - kind: straight
    length_m: 66.7
  - kind: transition
    length_m: 58.0
  - kind: curve
    length_m: 275.4
    radius_m: 2573.0
    cant_mm: 15.0
    direction: right
  - kind: transition
    length_m: 58.0
  - kind: straight
    length_m: 235.8
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 816.5
    end_m: 852.9
    condition: low
  - start_m: 1165.3
    end_m: 1258.0
    condition: very_low
  - start_m: 1441.7
    end_m: 1634.7
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.79
truth:
  vehicle: vehicles/g719_003.yaml
  creep_coefficient_scale: 0.976
track_database:
  radius_scale: 1.0
  cant_offset_mm: -4.8
  chainage_offset_m: -12.2
positioning:
  odometry_scale_error: -0.0089
  gnss_noise_m: 2.05
