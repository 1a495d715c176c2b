# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 30
name: g2026_030
seed: 1003311305
speed_mps: 18.68
track:
  geo_origin:
    lat_deg: 54.33166
    lon_deg: -0.67458
    heading_deg: 85.8
  sections:
  - kind: straight
    length_m: 753.7
  - kind: transition
    length_m: 41.6
  - kind: curve
    length_m: 257.1
    radius_m: 476.1
    cant_mm: 95.0
    direction: left
  - kind: transition
    length_m: 41.6
  - kind: straight
    length_m: 248.0
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 650.4
    end_m: 703.0
    condition: very_low
  - start_m: 1227.3
    end_m: 1259.2
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.4
truth:
  vehicle: vehicles/g2026_030.yaml
  creep_coefficient_scale: 0.886
track_database:
  radius_scale: 1.015
  cant_offset_mm: 8.0
  chainage_offset_m: -13.8
positioning:
  odometry_scale_error: -0.0075
  gnss_noise_m: 3.87
