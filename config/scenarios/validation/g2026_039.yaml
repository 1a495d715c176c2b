# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 39
name: g2026_039
seed: 1752262159
speed_mps: 34.16
track:
  geo_origin:
    lat_deg: 54.17291
    lon_deg: -2.50633
    heading_deg: 27.8
  sections:
  - kind: straight
    length_m: 797.8
  - kind: transition
    length_m: 98.1
  - kind: curve
    length_m: 287.5
    radius_m: 1562.2
    cant_mm: 75.0
    direction: right
  - kind: transition
    length_m: 98.1
  - kind: straight
    length_m: 70.7
  - kind: transition
    length_m: 73.9
  - kind: curve
    length_m: 221.8
    radius_m: 3365.5
    cant_mm: 35.0
    direction: right
  - kind: transition
    length_m: 73.9
  - kind: straight
    length_m: 77.5
  - kind: transition
    length_m: 63.2
  - kind: curve
    length_m: 327.3
    radius_m: 760.8
    cant_mm: 120.0
    direction: left
  - kind: transition
    length_m: 63.2
  - kind: straight
    length_m: 248.3
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 797.8
    end_m: 828.8
    condition: low
  - start_m: 1503.8
    end_m: 1534.8
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.87
truth:
  vehicle: vehicles/g2026_039.yaml
  creep_coefficient_scale: 0.856
track_database:
  radius_scale: 0.921
  cant_offset_mm: 7.5
  chainage_offset_m: 3.7
positioning:
  odometry_scale_error: -0.0091
  gnss_noise_m: 3.35
