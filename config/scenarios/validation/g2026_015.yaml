# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 15
name: g2026_015
seed: 726534954
speed_mps: 34.64
track:
  geo_origin:
    lat_deg: 55.7304
    lon_deg: -1.12691
    heading_deg: 261.6
  sections:
  - kind: straight
    length_m: 682.8
  - kind: transition
    length_m: 75.1
  - kind: curve
    length_m: 394.6
    radius_m: 2019.6
    cant_mm: 40.0
    direction: right
  - kind: transition
    length_m: 75.1
  - kind: straight
    length_m: 259.1
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 685.7
    end_m: 784.5
    condition: low
  - start_m: 957.8
    end_m: 1137.0
    condition: very_low
  - start_m: 1302.3
    end_m: 1383.0
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.95
truth:
  vehicle: vehicles/g2026_015.yaml
  creep_coefficient_scale: 1.066
track_database:
  radius_scale: 0.929
  cant_offset_mm: -7.0
  chainage_offset_m: -1.8
positioning:
  odometry_scale_error: -0.0085
  gnss_noise_m: 2.88
