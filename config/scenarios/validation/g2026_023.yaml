# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 23
name: g2026_023
seed: 1152771872
speed_mps: 36.5
track:
  geo_origin:
    lat_deg: 50.40266
    lon_deg: 0.36219
    heading_deg: 19.9
  sections:
  - kind: straight
    length_m: 733.9
  - kind: transition
    length_m: 78.4
  - kind: curve
    length_m: 358.6
    radius_m: 820.4
    cant_mm: 140.0
    direction: right
  - kind: transition
    length_m: 78.4
  - kind: straight
    length_m: 59.7
  - kind: transition
    length_m: 63.7
  - kind: curve
    length_m: 335.0
    radius_m: 4179.3
    cant_mm: 50.0
    direction: left
  - kind: transition
    length_m: 63.7
  - kind: straight
    length_m: 43.2
  - kind: transition
    length_m: 94.1
  - kind: curve
    length_m: 383.0
    radius_m: 724.3
    cant_mm: 150.0
    direction: right
  - kind: transition
    length_m: 94.1
  - kind: straight
    length_m: 164.2
  irregularity:
    kind: psd
    level: high
adhesion:
  default: wet
  patches:
  - start_m: 1367.5
    end_m: 1421.9
    condition: very_low
  - start_m: 2078.2
    end_m: 2174.6
    condition: low
  - start_m: 2354.4
    end_m: 2422.9
    condition: low
sensors:
  rate_hz: 500
  noise_scale: 1.65
truth:
  vehicle: vehicles/g2026_023.yaml
  creep_coefficient_scale: 1.018
track_database:
  radius_scale: 0.933
  cant_offset_mm: 7.1
  chainage_offset_m: -22.3
positioning:
  odometry_scale_error: -0.014
  gnss_noise_m: 4.58
