# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 14
name: g2026_014
seed: 151143770
speed_mps: 25.63
track:
  geo_origin:
    lat_deg: 50.85229
    lon_deg: 0.86558
    heading_deg: 256.0
  sections:
  - kind: straight
    length_m: 796.2
  - kind: transition
    length_m: 49.7
  - kind: curve
    length_m: 310.9
    radius_m: 662.3
    cant_mm: 120.0
    direction: left
  - kind: transition
    length_m: 49.7
  - kind: straight
    length_m: 46.7
  - kind: transition
    length_m: 62.1
  - kind: curve
    length_m: 210.9
    radius_m: 500.8
    cant_mm: 120.0
    direction: right
  - kind: transition
    length_m: 62.1
  - kind: straight
    length_m: 55.9
  - kind: transition
    length_m: 66.1
  - kind: curve
    length_m: 220.1
    radius_m: 1509.9
    cant_mm: 65.0
    direction: left
  - kind: transition
    length_m: 66.1
  - kind: straight
    length_m: 169.4
  irregularity:
    kind: psd
    level: low
adhesion:
  default: dry
  patches:
  - start_m: 1802.9
    end_m: 1916.3
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 0.82
truth:
  vehicle: vehicles/g2026_014.yaml
  creep_coefficient_scale: 0.996
track_database:
  radius_scale: 1.014
  cant_offset_mm: -2.0
  chainage_offset_m: -19.8
positioning:
  odometry_scale_error: 0.0119
  gnss_noise_m: 2.45
