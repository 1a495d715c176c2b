# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 51
name: g2026_051
seed: 1670143069
speed_mps: 18.04
track:
  geo_origin:
    lat_deg: 50.50693
    lon_deg: -1.48245
    heading_deg: 300.7
  sections:
  - kind: straight
    length_m: 739.8
  - kind: transition
    length_m: 51.6
  - kind: curve
    length_m: 319.3
    radius_m: 2154.4
    cant_mm: 20.0
    direction: right
  - kind: transition
    length_m: 51.6
  - kind: straight
    length_m: 56.7
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 386.4
    radius_m: 576.6
    cant_mm: 60.0
    direction: right
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 62.7
  - kind: transition
    length_m: 40.0
  - kind: curve
    length_m: 222.3
    radius_m: 314.9
    cant_mm: 110.0
    direction: left
  - kind: transition
    length_m: 40.0
  - kind: straight
    length_m: 267.0
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 1123.7
    end_m: 1160.7
    condition: very_low
  - start_m: 1498.9
    end_m: 1688.9
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.98
truth:
  vehicle: vehicles/g2026_051.yaml
  creep_coefficient_scale: 0.903
track_database:
  radius_scale: 0.925
  cant_offset_mm: -0.5
  chainage_offset_m: -9.2
positioning:
  odometry_scale_error: -0.0083
  gnss_noise_m: 3.13
