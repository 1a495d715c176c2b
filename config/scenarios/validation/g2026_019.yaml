# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 19
name: g2026_019
seed: 1680134958
speed_mps: 22.03
track:
  geo_origin:
    lat_deg: 52.25377
    lon_deg: -0.19699
    heading_deg: 308.6
  sections:
  - kind: straight
    length_m: 730.0
  - kind: transition
    length_m: 48.3
  - kind: curve
    length_m: 328.1
    radius_m: 575.1
    cant_mm: 115.0
    direction: right
  - kind: transition
    length_m: 48.3
  - kind: straight
    length_m: 60.1
  - kind: transition
    length_m: 55.9
  - kind: curve
    length_m: 281.7
    radius_m: 1188.2
    cant_mm: 40.0
    direction: left
  - kind: transition
    length_m: 55.9
  - kind: straight
    length_m: 165.8
  irregularity:
    kind: psd
    level: high
adhesion:
  default: dry
  patches:
  - start_m: 1378.1
    end_m: 1463.2
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.58
truth:
  vehicle: vehicles/g2026_019.yaml
  creep_coefficient_scale: 0.913
track_database:
  radius_scale: 1.062
  cant_offset_mm: -10.4
  chainage_offset_m: 23.4
positioning:
  odometry_scale_error: -0.0095
  gnss_noise_m: 4.37
