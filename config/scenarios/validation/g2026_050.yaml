# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 50
name: g2026_050
seed: 1172793230
speed_mps: 43.22
track:
  geo_origin:
    lat_deg: 53.01334
    lon_deg: 0.84116
    heading_deg: 116.0
  sections:
  - kind: straight
    length_m: 743.9
  - kind: transition
    length_m: 118.6
  - kind: curve
    length_m: 231.0
    radius_m: 1341.7
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 118.6
  - kind: straight
    length_m: 164.8
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 712.3
    end_m: 857.0
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.73
truth:
  vehicle: vehicles/g2026_050.yaml
  creep_coefficient_scale: 0.859
track_database:
  radius_scale: 1.072
  cant_offset_mm: -8.6
  chainage_offset_m: -16.7
positioning:
  odometry_scale_error: 0.0114
  gnss_noise_m: 4.61
