# rail-adhesion generate-suite --seed 719 --mismatch realistic: scenario 15
name: g719_015
seed: 1106433071
speed_mps: 32.48
track:
  geo_origin:
    lat_deg: 55.67635
    lon_deg: -2.53986
    heading_deg: 52.9
  sections:
  - kind: straight
    length_m: 652.2
  - kind: transition
    length_m: 51.8
  - kind: curve
    length_m: 279.6
    radius_m: 1400.2
    cant_mm: 110.0
    direction: right
  - kind: transition
    length_m: 51.8
  - kind: straight
    length_m: 58.7
  - kind: transition
    length_m: 83.2
  - kind: curve
    length_m: 393.0
    radius_m: 4830.0
    cant_mm: 25.0
    direction: left
  - kind: transition
    length_m: 83.2
  - kind: straight
    length_m: 58.7
  - kind: transition
    length_m: 52.0
  - kind: curve
    length_m: 174.1
    radius_m: 4337.5
    cant_mm: 20.0
    direction: left
  - kind: transition
    length_m: 52.0
  - kind: straight
    length_m: 293.1
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 665.8
    end_m: 793.2
    condition: very_low
  - start_m: 1411.7
    end_m: 1576.5
    condition: low
  - start_m: 1850.9
    end_m: 1920.9
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.78
truth:
  vehicle: vehicles/g719_015.yaml
  creep_coefficient_scale: 0.933
track_database:
  radius_scale: 0.989
  cant_offset_mm: 11.5
  chainage_offset_m: 6.0
positioning:
  odometry_scale_error: -0.0116
  gnss_noise_m: 4.0
