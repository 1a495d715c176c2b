# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 41
name: g2026_041
seed: 437310731
speed_mps: 29.29
track:
  geo_origin:
    lat_deg: 50.00421
    lon_deg: -0.27329
    heading_deg: 215.7
  sections:
  - kind: straight
    length_m: 753.1
  - kind: transition
    length_m: 46.7
  - kind: curve
    length_m: 236.1
    radius_m: 3536.3
    cant_mm: 30.0
    direction: left
  - kind: transition
    length_m: 46.7
  - kind: straight
    length_m: 199.4
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 904.3
    end_m: 1034.0
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.29
truth:
  vehicle: vehicles/g2026_041.yaml
  creep_coefficient_scale: 1.151
track_database:
  radius_scale: 1.003
  cant_offset_mm: 5.0
  chainage_offset_m: 10.3
positioning:
  odometry_scale_error: -0.0113
  gnss_noise_m: 4.49
