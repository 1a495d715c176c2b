# rail-adhesion generate-suite --seed 2026 --mismatch realistic: scenario 4
name: g2026_004
seed: 785838918
speed_mps: 52.8
track:
  geo_origin:
    lat_deg: 50.10775
    lon_deg: -0.26045
    heading_deg: 268.6
  sections:
  - kind: straight
    length_m: 656.6
  - kind: transition
    length_m: 141.9
  - kind: curve
    length_m: 382.0
    radius_m: 3768.3
    cant_mm: 75.0
    direction: right
  - kind: transition
    length_m: 141.9
  - kind: straight
    length_m: 58.8
  - kind: transition
    length_m: 148.0
  - kind: curve
    length_m: 222.6
    radius_m: 2775.0
    cant_mm: 105.0
    direction: right
  - kind: transition
    length_m: 148.0
  - kind: straight
    length_m: 72.4
  - kind: transition
    length_m: 90.7
  - kind: curve
    length_m: 340.4
    radius_m: 3025.8
    cant_mm: 100.0
    direction: right
  - kind: transition
    length_m: 90.7
  - kind: straight
    length_m: 240.5
  irregularity:
    kind: psd
    level: low
adhesion:
  default: wet
  patches:
  - start_m: 1695.1
    end_m: 1788.1
    condition: very_low
  - start_m: 2126.9
    end_m: 2239.6
    condition: very_low
  - start_m: 2398.0
    end_m: 2480.1
    condition: very_low
sensors:
  rate_hz: 500
  noise_scale: 1.49
truth:
  vehicle: vehicles/g2026_004.yaml
  creep_coefficient_scale: 1.083
track_database:
  radius_scale: 1.008
  cant_offset_mm: 8.1
  chainage_offset_m: -3.9
positioning:
  odometry_scale_error: -0.0148
  gnss_noise_m: 3.49
