# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 40
name: g2026_040
seed: 1958573915
speed_mps: 44.38
track:
  geo_origin:
    lat_deg: 55.6522
    lon_deg: -1.14243
    heading_deg: 262.0
  sections:
  - kind: straight
    length_m: 651.0
  - kind: transition
    length_m: 75.5
  - kind: curve
    length_m: 161.5
    radius_m: 2051.9
    cant_mm: 70.0
    direction: right
  - kind: transition
    length_m: 75.5
  - kind: straight
    length_m: 56.7
  - kind: transition
    length_m: 105.8
  - kind: curve
    length_m: 162.3
    radius_m: 1555.8
    cant_mm: 110.0
    direction: left
  - kind: transition
    length_m: 105.8
  - kind: straight
    length_m: 48.9
  - kind: transition
    length_m: 95.0
  - kind: curve
    length_m: 251.2
    radius_m: 3825.1
    cant_mm: 60.0
    direction: right
  - kind: transition
    length_m: 95.0
  - kind: straight
    length_m: 158.6
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 1010.8
    end_m: 1149.3
    condition: low
  - start_m: 1776.4
    end_m: 1876.7
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.36
truth:
  vehicle: vehicles/g2026_040.yaml
  creep_coefficient_scale: 1.106
track_database:
  radius_scale: 0.955
  cant_offset_mm: -6.6
  chainage_offset_m: 2.4
positioning:
  odometry_scale_error: 0.0067
  gnss_noise_m: 2.63
