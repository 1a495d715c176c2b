# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 12
name: g2026_012
seed: 224550528
speed_mps: 33.02
track:
  geo_origin:
    lat_deg: 51.9262
    lon_deg: -0.85301
    heading_deg: 83.8
  sections:
  - kind: straight
    length_m: 764.3
  - kind: transition
    length_m: 88.8
  - kind: curve
    length_m: 292.9
    radius_m: 576.7
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 88.8
  - kind: straight
    length_m: 53.4
  - kind: transition
    length_m: 68.4
  - kind: curve
    length_m: 158.0
    radius_m: 4194.4
    cant_mm: 25.0
    direction: left
  - kind: transition
    length_m: 68.4
  - kind: straight
    length_m: 264.0
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 1086.0
    end_m: 1144.7
    condition: low
  - start_m: 1315.8
    end_m: 1420.3
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.08
truth:
  vehicle: vehicles/g2026_012.yaml
  creep_coefficient_scale: 0.943
track_database:
  radius_scale: 0.975
  cant_offset_mm: 6.1
  chainage_offset_m: -3.2
positioning:
  odometry_scale_error: 0.0142
  gnss_noise_m: 3.19
