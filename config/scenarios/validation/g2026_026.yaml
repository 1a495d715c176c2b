# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 26
name: g2026_026
seed: 649244442
speed_mps: 33.7
track:
  geo_origin:
    lat_deg: 55.89315
    lon_deg: -3.69303
    heading_deg: 58.6
  sections:
  - kind: straight
    length_m: 783.0
  - kind: transition
    length_m: 50.7
  - kind: curve
    length_m: 194.2
    radius_m: 601.1
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 50.7
  - kind: straight
    length_m: 48.7
  - kind: transition
    length_m: 64.6
  - kind: curve
    length_m: 284.8
    radius_m: 701.2
    cant_mm: 125.0
    direction: right
  - kind: transition
    length_m: 64.6
  - kind: straight
    length_m: 179.0
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 749.6
    end_m: 882.8
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.71
truth:
  vehicle: vehicles/g2026_026.yaml
  creep_coefficient_scale: 1.167
track_database:
  radius_scale: 1.01
  cant_offset_mm: 1.3
  chainage_offset_m: 5.9
positioning:
  odometry_scale_error: -0.0114
  gnss_noise_m: 2.31
