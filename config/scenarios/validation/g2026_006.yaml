# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 6
name: g2026_006
seed: 1843566247
speed_mps: 27.97
track:
  geo_origin:
    lat_deg: 52.10592
    lon_deg: 0.9165
    heading_deg: 174.0
  sections:
  - kind: straight
    length_m: 745.4
  - kind: transition
    length_m: 50.9
  - kind: curve
    length_m: 376.6
    radius_m: 1042.9
    cant_mm: 110.0
    direction: right
  - kind: transition
    length_m: 50.9
  - kind: straight
    length_m: 232.8
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 1014.7
    end_m: 1111.1
    condition: very_low
  - start_m: 1281.4
    end_m: 1373.1
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 0.87
truth:
  vehicle: vehicles/g2026_006.yaml
  creep_coefficient_scale: 1.112
track_database:
  radius_scale: 0.977
  cant_offset_mm: -11.2
  chainage_offset_m: -6.6
positioning:
  odometry_scale_error: -0.0148
  gnss_noise_m: 3.24
